//! Measured signals from CSV files (in progress: see the next commit).
