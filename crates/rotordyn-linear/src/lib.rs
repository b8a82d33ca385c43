//! rotordyn-linear
