//! Bundled analysis of one observation point (in progress: see the next commit).
