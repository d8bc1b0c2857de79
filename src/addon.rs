//! The Blender add-on (`blender/motion_doodles/`) as an installable `.zip`: one folder
//! `motion_doodles/` with the legacy `bl_info` in its `__init__.py` (Blender 3.4 to 4.1, and
//! later as a legacy add-on) and a `blender_manifest.toml` (an extension, 4.2 and later).

/// The add-on's files: path inside the zip, contents.
pub const FILES: [(&str, &str); 3] = [
    ("motion_doodles/__init__.py", include_str!("../blender/motion_doodles/__init__.py")),
    ("motion_doodles/bridge.py", include_str!("../blender/motion_doodles/bridge.py")),
    ("motion_doodles/blender_manifest.toml", include_str!("../blender/motion_doodles/blender_manifest.toml")),
];

/// The add-on as a zip archive (stored, not compressed: it is small), its bytes the same on
/// every run (no clock in it: every entry is dated 1980-01-01).
#[must_use]
pub fn zip() -> Vec<u8> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    let le16 = |v: &mut Vec<u8>, x: u16| v.extend_from_slice(&x.to_le_bytes());
    let le32 = |v: &mut Vec<u8>, x: u32| v.extend_from_slice(&x.to_le_bytes());
    // DOS date 1980-01-01, time 00:00.
    let (time, date) = (0u16, (1 << 5) | 1);
    for (name, text) in FILES {
        let data = text.as_bytes();
        let crc = crc32fast::hash(data);
        let size = data.len() as u32;
        let offset = out.len() as u32;
        le32(&mut out, 0x0403_4b50);
        for x in [20, 0, 0, time, date] {
            le16(&mut out, x);
        }
        for x in [crc, size, size] {
            le32(&mut out, x);
        }
        le16(&mut out, name.len() as u16);
        le16(&mut out, 0);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(data);
        le32(&mut central, 0x0201_4b50);
        // Made by Unix (so the attributes below count), version 2.0.
        for x in [0x0314, 20, 0, 0, time, date] {
            le16(&mut central, x);
        }
        for x in [crc, size, size] {
            le32(&mut central, x);
        }
        for x in [name.len() as u16, 0, 0, 0, 0] {
            le16(&mut central, x);
        }
        // External attributes: a regular file, rw-r--r--.
        le32(&mut central, 0o100_644 << 16);
        le32(&mut central, offset);
        central.extend_from_slice(name.as_bytes());
    }
    let (start, size) = (out.len() as u32, central.len() as u32);
    out.extend_from_slice(&central);
    le32(&mut out, 0x0605_4b50);
    for x in [0, 0, FILES.len() as u16, FILES.len() as u16] {
        le16(&mut out, x);
    }
    le32(&mut out, size);
    le32(&mut out, start);
    le16(&mut out, 0);
    out
}
