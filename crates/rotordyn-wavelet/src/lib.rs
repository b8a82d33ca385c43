//! rotordyn-wavelet
