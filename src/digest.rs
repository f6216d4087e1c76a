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

/// The XXH64 digest (seed 0) of what `reader` yields, as 16 lower-case hex digits, with the
/// number of bytes read: [`digest_hex`] of them, through a buffer of 32 KiB instead of the
/// whole text in memory.
pub fn digest_hex_of_reader(mut reader: impl std::io::Read) -> std::io::Result<(u64, String)> {
    let mut hasher = Xxh64::new();
    let mut buffer = [0u8; 1 << 15];
    loop {
        match reader.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => hasher.update(&buffer[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok((hasher.total, format!("{:016x}", hasher.finish())))
}

/// XXH64 with seed 0.
fn xxh64(bytes: &[u8]) -> u64 {
    let mut hasher = Xxh64::new();
    hasher.update(bytes);
    hasher.finish()
}

/// XXH64 (seed 0) over bytes given in parts: the four lanes over every whole 32-byte stripe,
/// the bytes of an unfinished stripe kept until the next part or the end.
struct Xxh64 {
    lanes: [u64; 4],
    stripe: [u8; 32],
    buffered: usize,
    total: u64,
}

impl Xxh64 {
    fn new() -> Self {
        Self {
            lanes: [
                PRIME_1.wrapping_add(PRIME_2),
                PRIME_2,
                0,
                0u64.wrapping_sub(PRIME_1),
            ],
            stripe: [0; 32],
            buffered: 0,
            total: 0,
        }
    }

    fn update(&mut self, mut bytes: &[u8]) {
        self.total += bytes.len() as u64;
        if self.buffered > 0 {
            let take = bytes.len().min(32 - self.buffered);
            self.stripe[self.buffered..self.buffered + take].copy_from_slice(&bytes[..take]);
            self.buffered += take;
            bytes = &bytes[take..];
            if self.buffered < 32 {
                return;
            }
            let stripe = self.stripe;
            self.consume(&stripe);
            self.buffered = 0;
        }
        let stripes = bytes.chunks_exact(32);
        let rest = stripes.remainder();
        for stripe in stripes {
            self.consume(stripe);
        }
        self.stripe[..rest.len()].copy_from_slice(rest);
        self.buffered = rest.len();
    }

    fn consume(&mut self, stripe: &[u8]) {
        for (lane, word) in self.lanes.iter_mut().zip(stripe.chunks_exact(8)) {
            *lane = round(*lane, le_u64(word));
        }
    }

    fn finish(&self) -> u64 {
        let mut acc = if self.total >= 32 {
            let [v1, v2, v3, v4] = self.lanes;
            let mut acc = v1
                .rotate_left(1)
                .wrapping_add(v2.rotate_left(7))
                .wrapping_add(v3.rotate_left(12))
                .wrapping_add(v4.rotate_left(18));
            for lane in self.lanes {
                acc = (acc ^ round(0, lane))
                    .wrapping_mul(PRIME_1)
                    .wrapping_add(PRIME_4);
            }
            acc
        } else {
            PRIME_5
        };
        acc = acc.wrapping_add(self.total);
        let mut rest = &self.stripe[..self.buffered];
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

    /// The digest of bytes read in parts of any size is the digest of them whole: parts that
    /// end inside a stripe, that fill one, and a reader that hands out few bytes at a time.
    #[test]
    fn in_parts_as_whole() {
        struct Trickle<'a>(&'a [u8], usize);
        impl std::io::Read for Trickle<'_> {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                let n = self.1.min(buf.len()).min(self.0.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let bytes: Vec<u8> = (0..=255u8).cycle().take(768).collect();
        let reference = [(0, "ef46db3751d8e999"), (3, "44bc2cf5ad770999")];
        for (len, digest) in reference {
            let text = &b"abc"[..len];
            let read = super::digest_hex_of_reader(Trickle(text, 1)).unwrap();
            assert_eq!(read, (len as u64, digest.to_string()));
        }
        for part in [1, 3, 8, 31, 32, 33, 100, 768, 1 << 16] {
            let read = super::digest_hex_of_reader(Trickle(&bytes, part)).unwrap();
            assert_eq!(
                read,
                (768, "8e03c838c596036f".to_string()),
                "parts of {part}"
            );
        }
        let big: Vec<u8> = (0..200_003u32).map(|i| (i * 7 % 251) as u8).collect();
        let whole = digest_hex(&big);
        for part in [5, 4096, 40_000] {
            let read = super::digest_hex_of_reader(Trickle(&big, part)).unwrap();
            assert_eq!(read.1, whole, "parts of {part}");
        }
    }
}
