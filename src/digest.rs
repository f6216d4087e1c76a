//! FNV-1a, 64 bit (Fowler, Noll, Vo: offset basis 0xcbf29ce484222325, prime 0x100000001b3): the
//! digest of a file's bytes that hevsize records and checks, an integrity check against edits
//! and corruption, not against a deliberate forger (who can recompute it).

/// The FNV-1a 64 digest of `bytes` as 16 lower-case hex digits, zero-padded.
pub fn digest_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_test_vectors() {
        assert_eq!(digest_hex(b""), "cbf29ce484222325");
        assert_eq!(digest_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(digest_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn always_sixteen_digits() {
        // some input has a digest with leading zero digits; the width stays 16
        let short = (0u32..100_000)
            .map(|i| digest_hex(&i.to_le_bytes()))
            .find(|d| d.starts_with('0'))
            .expect("a digest below 2^60 among 100 000 inputs");
        assert_eq!(short.len(), 16);
    }
}
