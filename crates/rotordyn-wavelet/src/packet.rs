//! The full wavelet packet tree (MATLAB `wpdec`, pywt `WaveletPacket`).
//!
//! Every node of level j−1 is split by the same DWT step ([`crate::dwt`]) into an
//! approximation child `a` and a detail child `d`; children are never swapped.
//! Node p of level j (natural / Paley order) is the path read as a binary number
//! with a = 0, d = 1 and the first letter most significant, so the children of
//! node p are 2p (a) and 2p+1 (d). All nodes of one level have the same length
//! (it depends only on the parent's length), so a level is stored as one flat
//! buffer of 2^j · len_j values, node p at offset p·len_j.
//!
//! Depth limit: 2^level ≤ n (at least one input sample per terminal band);
//! MATLAB and pywt (with `maxlevel` given) go deeper, but such bands carry no
//! information about the record.

use crate::dwt::{analyse, dwt_len, extend_into};
use crate::error::{check_signal, Result, WaveletError};
use crate::mode::ExtensionMode;
use crate::wavelet::Wavelet;

/// Deepest decomposition level allowed for `n` samples: ⌊log₂ n⌋ (0 for n ≤ 1).
pub fn max_level(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        (usize::BITS - 1 - n.leading_zeros()) as usize
    }
}

/// Checks 1 ≤ level ≤ [`max_level`]`(n)`.
pub(crate) fn check_level(level: usize, n: usize) -> Result<()> {
    if level == 0 {
        return Err(WaveletError::LevelZero);
    }
    let max = max_level(n);
    if level > max {
        return Err(WaveletError::LevelTooDeep {
            level,
            n,
            max_level: max,
        });
    }
    Ok(())
}

/// Reusable buffers for the packet tree: the extension scratch and two level
/// buffers used in ping-pong. After the first call of a given size no further
/// allocation happens.
#[derive(Debug, Clone, Default)]
pub struct PacketWorkspace {
    ext: Vec<f64>,
    cur: Vec<f64>,
    next: Vec<f64>,
}

/// The terminal nodes of a decomposition, borrowed from a [`PacketWorkspace`].
#[derive(Debug, Clone, Copy)]
pub struct PacketLeaves<'a> {
    level: usize,
    node_len: usize,
    data: &'a [f64],
}

impl<'a> PacketLeaves<'a> {
    /// Decomposition level j (2^j terminal nodes).
    pub fn level(&self) -> usize {
        self.level
    }

    /// Number of terminal nodes, 2^level.
    pub fn n_nodes(&self) -> usize {
        1 << self.level
    }

    /// Coefficients per node at this level.
    pub fn node_len(&self) -> usize {
        self.node_len
    }

    /// Coefficients of the node with natural (Paley) index `p`, or `None` if
    /// p ≥ 2^level.
    pub fn node(&self, p: usize) -> Option<&'a [f64]> {
        let start = p.checked_mul(self.node_len)?;
        self.data.get(start..start.checked_add(self.node_len)?)
    }

    /// All nodes in natural (Paley) order.
    pub fn nodes(&self) -> std::slice::ChunksExact<'a, f64> {
        self.data.chunks_exact(self.node_len.max(1))
    }
}

impl PacketWorkspace {
    /// An empty workspace (buffers grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Decomposes `x` to `level` and returns the 2^level terminal nodes in
    /// natural order.
    ///
    /// # Errors
    /// [`WaveletError::EmptySignal`], [`WaveletError::NonFiniteSample`],
    /// [`WaveletError::LevelZero`], [`WaveletError::LevelTooDeep`], and a
    /// filter-bank error if `wavelet` was built inconsistently by hand.
    pub fn decompose(
        &mut self,
        x: &[f64],
        wavelet: &Wavelet,
        level: usize,
        mode: ExtensionMode,
    ) -> Result<PacketLeaves<'_>> {
        check_signal(x, "x")?;
        check_level(level, x.len())?;
        wavelet.validate()?;
        let lf = wavelet.filter_len();
        let Self { ext, cur, next } = self;

        let mut len = dwt_len(x.len(), lf, mode);
        cur.resize(2 * len, 0.0);
        extend_into(x, lf, mode, ext);
        let (ca, cd) = cur.split_at_mut(len);
        analyse(ext, wavelet, ca, cd);

        for j in 2..=level {
            let parents = 1usize << (j - 1);
            let child_len = dwt_len(len, lf, mode);
            next.resize(2 * parents * child_len, 0.0);
            for (p, node) in cur[..parents * len].chunks_exact(len).enumerate() {
                extend_into(node, lf, mode, ext);
                let out = &mut next[2 * p * child_len..(2 * p + 2) * child_len];
                let (ca, cd) = out.split_at_mut(child_len);
                analyse(ext, wavelet, ca, cd);
            }
            std::mem::swap(cur, next);
            len = child_len;
        }
        Ok(PacketLeaves {
            level,
            node_len: len,
            data: &cur[..(1usize << level) * len],
        })
    }
}

/// The terminal nodes of the level-`level` wavelet packet tree of `x`, in
/// natural (Paley) order: `leaves[p]` is the node whose path (a = 0, d = 1, first
/// letter most significant) reads p in binary — MATLAB `leaves(wpdec(x, level,
/// w))` order, pywt `get_level(level, 'natural')`.
///
/// Convenience wrapper that allocates; use [`PacketWorkspace`] in loops.
///
/// # Errors
/// As [`PacketWorkspace::decompose`].
pub fn wavelet_packet_leaves(
    x: &[f64],
    wavelet: &Wavelet,
    level: usize,
    mode: ExtensionMode,
) -> Result<Vec<Vec<f64>>> {
    let mut ws = PacketWorkspace::new();
    let leaves = ws.decompose(x, wavelet, level, mode)?;
    Ok(leaves.nodes().map(<[f64]>::to_vec).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dwt::dwt;

    #[test]
    fn levels() {
        assert_eq!(max_level(1), 0);
        assert_eq!(max_level(16), 4);
        assert_eq!(max_level(31), 4);
        assert!(matches!(check_level(0, 100), Err(WaveletError::LevelZero)));
        assert!(matches!(
            check_level(7, 100),
            Err(WaveletError::LevelTooDeep { max_level: 6, .. })
        ));
    }

    /// Level 2 built by hand from three `dwt` calls (aa, ad, da, dd) must equal the
    /// tree's natural order exactly (same arithmetic, so bit-identical).
    #[test]
    fn natural_order_by_hand() {
        let w = Wavelet::from_name("db3").unwrap();
        let x: Vec<f64> = (0..37)
            .map(|i| (0.3 * i as f64).sin() + 0.01 * i as f64)
            .collect();
        for mode in [
            ExtensionMode::Symmetric,
            ExtensionMode::Periodization,
            ExtensionMode::Zero,
        ] {
            let (a, d) = dwt(&x, &w, mode).unwrap();
            let (aa, ad) = dwt(&a, &w, mode).unwrap();
            let (da, dd) = dwt(&d, &w, mode).unwrap();
            let leaves = wavelet_packet_leaves(&x, &w, 2, mode).unwrap();
            assert_eq!(leaves, vec![aa, ad, da, dd]);
        }
    }
}
