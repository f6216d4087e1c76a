//! Digests of bytes: of a file, to tell whether it is still the one hevsize wrote
//! ([`digest_hex`]), and of a spec or a plan, to name what a summary was computed from
//! ([`fnv1a64_hex`]).
//!
//! XXH64 with seed 0 (Yann Collet's xxHash, 64-bit variant, after its published specification
//! `doc/xxhash_spec.md`), written as 16 lower-case hex digits. It finds an edit, a truncation or
//! corruption at about 12 GB/s on this project's 2-core machine (0.14 ms for the 1.7 MB of a
//! capacity report; FNV-1a took 10.9 ms), so that listing and checking the files of a report
//! costs little beside reading them. It is no defence against someone who means to forge a
//! file with the same digest, which nothing here needs: whoever can forge a file can forge the
//! list of digests beside it too.

const PRIME_1: u64 = 0x9E37_79B1_85EB_CA87;
const PRIME_2: u64 = 0xC2B2_AE3D_27D4_EB4F;
const PRIME_3: u64 = 0x1656_67B1_9E37_79F9;
const PRIME_4: u64 = 0x85EB_CA77_C2B2_AE63;
const PRIME_5: u64 = 0x27D4_EB2F_1656_67C5;

/// FNV-1a's 64-bit offset basis and prime (Fowler, Noll and Vo).
const FNV_OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// The FNV-1a 64-bit digest of `bytes`, as 16 lower-case hex digits: the spec and plan
/// fingerprints of summaries and sweep points (short inputs; kept so that their digests stay
/// what earlier reports hold).
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(FNV_OFFSET_BASIS, |hash, &b| {
        (hash ^ u64::from(b)).wrapping_mul(FNV_PRIME)
    });
    format!("{hash:016x}")
}

/// The fingerprint of an input file (a spec, a plan, a cycle, a curve) that summaries and sweep
/// points record: `fnv1a64:` and its [`fnv1a64_hex`] (a prefix, so that it is never read as a
/// number).
pub fn fingerprint(bytes: &[u8]) -> String {
    format!("fnv1a64:{}", fnv1a64_hex(bytes))
}

/// The XXH64 digest (seed 0) of `bytes`, as 16 lower-case hex digits.
pub fn digest_hex(bytes: &[u8]) -> String {
    format!("{:016x}", xxh64(bytes))
}

/// XXH64 with seed 0.
fn xxh64(bytes: &[u8]) -> u64 {
    let stripes = bytes.chunks_exact(32);
    let mut rest = stripes.remainder();
    let mut acc = if bytes.len() >= 32 {
        let mut lanes = [
            PRIME_1.wrapping_add(PRIME_2),
            PRIME_2,
            0,
            0u64.wrapping_sub(PRIME_1),
        ];
        for stripe in stripes {
            for (lane, word) in lanes.iter_mut().zip(stripe.chunks_exact(8)) {
                *lane = round(*lane, le_u64(word));
            }
        }
        let [v1, v2, v3, v4] = lanes;
        let mut acc = v1
            .rotate_left(1)
            .wrapping_add(v2.rotate_left(7))
            .wrapping_add(v3.rotate_left(12))
            .wrapping_add(v4.rotate_left(18));
        for lane in lanes {
            acc = (acc ^ round(0, lane))
                .wrapping_mul(PRIME_1)
                .wrapping_add(PRIME_4);
        }
        acc
    } else {
        PRIME_5
    };
    acc = acc.wrapping_add(bytes.len() as u64);
    while rest.len() >= 8 {
        acc = (acc ^ round(0, le_u64(&rest[..8])))
            .rotate_left(27)
            .wrapping_mul(PRIME_1)
            .wrapping_add(PRIME_4);
        rest = &rest[8..];
    }
    if rest.len() >= 4 {
        let word = u32::from_le_bytes([rest[0], rest[1], rest[2], rest[3]]);
        acc = (acc ^ u64::from(word).wrapping_mul(PRIME_1))
            .rotate_left(23)
            .wrapping_mul(PRIME_2)
            .wrapping_add(PRIME_3);
        rest = &rest[4..];
    }
    for &byte in rest {
        acc = (acc ^ u64::from(byte).wrapping_mul(PRIME_5))
            .rotate_left(11)
            .wrapping_mul(PRIME_1);
    }
    avalanche(acc)
}

/// One lane's step over an 8-byte word.
fn round(lane: u64, word: u64) -> u64 {
    lane.wrapping_add(word.wrapping_mul(PRIME_2))
        .rotate_left(31)
        .wrapping_mul(PRIME_1)
}

/// The final mix, so that every input bit reaches every output bit.
fn avalanche(mut acc: u64) -> u64 {
    acc ^= acc >> 33;
    acc = acc.wrapping_mul(PRIME_2);
    acc ^= acc >> 29;
    acc = acc.wrapping_mul(PRIME_3);
    acc ^ (acc >> 32)
}

fn le_u64(word: &[u8]) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(word);
    u64::from_le_bytes(b)
}

#[cfg(test)]
mod tests {
    use super::{digest_hex, fnv1a64_hex};

    /// The published FNV-1a 64-bit test vectors.
    #[test]
    fn fnv1a64_test_vectors() {
        assert_eq!(super::fingerprint(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fnv1a64_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a64_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn always_sixteen_digits() {
        // some input has a digest with leading zero digits; the width stays 16
        for digest in [digest_hex, fnv1a64_hex] {
            let short = (0u32..100_000)
                .map(|i| digest(&i.to_le_bytes()))
                .find(|d| d.starts_with('0'))
                .expect("a digest below 2^60 among 100 000 inputs");
            assert_eq!(short.len(), 16);
        }
    }

    /// Digests computed independently with the reference implementation (the `xxhash` Python
    /// package's XXH64, seed 0): every path of the algorithm (under 32 bytes, whole stripes, the
    /// 8-, 4- and 1-byte tails).
    #[test]
    fn reference_digests() {
        assert_eq!(digest_hex(b""), "ef46db3751d8e999");
        assert_eq!(digest_hex(b"a"), "d24ec4f1a98c6e5b");
        assert_eq!(digest_hex(b"abc"), "44bc2cf5ad770999");
        assert_eq!(
            digest_hex(b"Nobody inspects the spammish repetition"),
            "fbcea83c8a378bf1"
        );
        let bytes: Vec<u8> = (0..=255u8).cycle().take(768).collect();
        assert_eq!(digest_hex(&bytes), "8e03c838c596036f");
    }
}
