//! Shared helpers of the integration tests: scratch directories and a PNG structure check.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A fresh scratch directory for one test (removed first if it exists).
pub fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("rotordyn-plot-tests-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) as specified for PNG chunks
/// (PNG spec §5.5); bitwise implementation, independent of any encoder.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// Checks a PNG file structurally (signature, chunk lengths and CRCs, IHDR first with the
/// given size and RGB8 colour type, at least one IDAT, IEND last) and returns (width, height).
pub fn check_png(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).expect("read png");
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "PNG signature of {}",
        path.display()
    );
    let mut i = 8;
    let mut first = true;
    let mut dims = (0, 0);
    let mut idat = 0usize;
    let mut last = [0u8; 4];
    while i + 12 <= b.len() {
        let len = u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]) as usize;
        let ty = &b[i + 4..i + 8];
        let data = &b[i + 8..i + 8 + len];
        let crc = u32::from_be_bytes([
            b[i + 8 + len],
            b[i + 9 + len],
            b[i + 10 + len],
            b[i + 11 + len],
        ]);
        assert_eq!(
            crc32(&b[i + 4..i + 8 + len]),
            crc,
            "CRC of chunk {:?}",
            String::from_utf8_lossy(ty)
        );
        if first {
            assert_eq!(ty, b"IHDR");
            dims = (
                u32::from_be_bytes([data[0], data[1], data[2], data[3]]),
                u32::from_be_bytes([data[4], data[5], data[6], data[7]]),
            );
            assert_eq!(data[8], 8, "bit depth");
            assert_eq!(data[9], 2, "colour type RGB");
            first = false;
        }
        if ty == b"IDAT" {
            idat += len;
        }
        last.copy_from_slice(ty);
        i += 12 + len;
    }
    assert_eq!(i, b.len(), "trailing bytes after the last chunk");
    assert_eq!(&last, b"IEND");
    assert!(idat > 0, "no image data");
    dims
}

/// Reads an SVG file and checks the root element's size.
pub fn read_svg(path: &Path, size: (u32, u32)) -> String {
    let s = std::fs::read_to_string(path).expect("read svg");
    assert!(s.starts_with("<svg"), "SVG root element");
    assert!(
        s.contains(&format!("width=\"{}\" height=\"{}\"", size.0, size.1)),
        "SVG size"
    );
    assert!(s.trim_end().ends_with("</svg>"));
    s
}

/// Asserts that each text occurs as the content of an SVG `<text>` element.
pub fn assert_texts(svg: &str, texts: &[&str]) {
    for t in texts {
        let escaped = t
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        assert!(
            svg.contains(&format!(">\n{escaped}\n</text>"))
                || svg.contains(&format!(">{escaped}</text>")),
            "SVG lacks text {t:?}"
        );
    }
}

/// The test data crate-independent check that no file of `stem` exists.
pub fn assert_no_output(stem: &Path) {
    for ext in ["svg", "png"] {
        let mut p = stem.as_os_str().to_owned();
        p.push(format!(".{ext}"));
        assert!(
            !Path::new(&p).exists(),
            "{} should not exist",
            Path::new(&p).display()
        );
    }
}
