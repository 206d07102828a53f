//! Data-parallel loops over chunks, with rayon when the `rayon` feature is on.

/// Calls `f(index, chunk)` for each `chunk_len`-long chunk of `data`.
pub(crate) fn for_each_chunk<T: Send>(
    data: &mut [T],
    chunk_len: usize,
    f: impl Fn(usize, &mut [T]) + Sync + Send,
) {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        data.par_chunks_mut(chunk_len)
            .enumerate()
            .for_each(|(i, c)| f(i, c));
    }
    #[cfg(not(feature = "rayon"))]
    data.chunks_mut(chunk_len)
        .enumerate()
        .for_each(|(i, c)| f(i, c));
}

/// Calls `f(chunk, state)` for each `chunk_len`-long chunk of `data`, paired with one element
/// of `states` (at least as many as there are chunks).
pub(crate) fn for_each_chunk_with<T: Send, S: Send>(
    data: &mut [T],
    chunk_len: usize,
    states: &mut [S],
    f: impl Fn(&mut [T], &mut S) + Sync + Send,
) {
    debug_assert!(states.len() >= data.len().div_ceil(chunk_len));
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        data.par_chunks_mut(chunk_len)
            .zip(states.par_iter_mut())
            .for_each(|(c, s)| f(c, s));
    }
    #[cfg(not(feature = "rayon"))]
    data.chunks_mut(chunk_len)
        .zip(states.iter_mut())
        .for_each(|(c, s)| f(c, s));
}

/// The number of worker threads.
pub(crate) fn threads() -> usize {
    #[cfg(feature = "rayon")]
    return rayon::current_num_threads();
    #[cfg(not(feature = "rayon"))]
    1
}
