//! rotordyn-io
