//! The stored form of a meshcat scene kept with a stream recorded from it
//! (the studio's `meshcat_poses` streams): the commands that drew its
//! objects, each a u32 little-endian length and then its msgpack bytes. The
//! database and bundles (`streams/<demo>/<name>.scene`) hold it this way.

/// Commands as one blob.
pub fn pack_commands<C: AsRef<[u8]>>(commands: &[C]) -> Vec<u8> {
    let mut out = Vec::with_capacity(commands.iter().map(|c| c.as_ref().len() + 4).sum());
    for c in commands {
        let c = c.as_ref();
        out.extend_from_slice(&(c.len() as u32).to_le_bytes());
        out.extend_from_slice(c);
    }
    out
}

/// The commands of a blob [`pack_commands`] made; `None` when it is cut short.
pub fn unpack_commands(blob: &[u8]) -> Option<Vec<Vec<u8>>> {
    let mut out = Vec::new();
    let mut rest = blob;
    while !rest.is_empty() {
        let (len, tail) = rest.split_first_chunk::<4>()?;
        let len = u32::from_le_bytes(*len) as usize;
        if tail.len() < len {
            return None;
        }
        out.push(tail[..len].to_vec());
        rest = &tail[len..];
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_round_trip_through_their_blob_and_a_cut_blob_is_refused() {
        let commands: [&[u8]; 3] = [b"one", b"", b"three"];
        let blob = pack_commands(&commands);
        assert_eq!(unpack_commands(&blob).unwrap(), commands);
        assert!(unpack_commands(&blob[..blob.len() - 1]).is_none());
        assert!(unpack_commands(&blob[..2]).is_none());
        assert_eq!(unpack_commands(&[]).unwrap(), Vec::<Vec<u8>>::new());
    }
}
