//! Randomly damaged scene files load or fail with a located error, but never panic.

use std::path::PathBuf;

use turbid_scene::xml::load_str;

#[test]
fn damaged_scenes() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenes");
    const INTERESTING: &[u8] = b"<>/=\"'$ &;0123456789.,-xyz";
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for name in ["include_main.xml", "legacy.xml", "parts/materials.xml"] {
        let file = dir.join(name);
        let original = std::fs::read(&file).unwrap();
        let mut errors = 0;
        for _ in 0..1000 {
            let mut bytes = original.clone();
            for _ in 0..1 + next() % 3 {
                if bytes.is_empty() {
                    break;
                }
                let at = (next() % bytes.len() as u64) as usize;
                match next() % 3 {
                    0 => bytes[at] = INTERESTING[(next() % INTERESTING.len() as u64) as usize],
                    1 => {
                        bytes.remove(at);
                    }
                    _ => bytes.truncate(at.max(1)),
                }
            }
            let text = String::from_utf8_lossy(&bytes);
            if let Err(e) = load_str(&text, &file, &[]) {
                errors += 1;
                let loc = e.loc.as_ref().expect("every scene error has a location");
                assert!(loc.line > 0, "{e}");
            }
        }
        assert!(errors > 0);
    }
}
