//! rotordyn-plot
