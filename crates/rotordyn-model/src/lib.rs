//! rotordyn-model
