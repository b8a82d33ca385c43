//! rotordyn-transient
