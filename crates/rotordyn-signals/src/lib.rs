//! rotordyn-signals
