//! A front-to-back pass in two halves side by side, with the same result as the serial pass.
//!
//! The paper's removal ([`super::los::prune`]) and the refinement ([`super::refine::refine`])
//! walk the path once per pass, and what they do at a vertex depends only on the vertex and on
//! what the pass left just before it (the last vertex it kept). So the second half can be walked
//! at once from a guess of that state; when the first half ends in another state, the serial walk
//! goes on from there only until its state at some vertex is the one the guessed walk had there
//! (from then on the two walks are the same), and the guessed walk's output is taken from that
//! vertex on. On a path of thousands of vertices the walks meet within a few.

use crate::threads;

/// Walks `0..n` from `start` with `step(state, j) → (output, next state)`, collecting the
/// outputs; from `parallel_min` items, in two halves side by side, the second one from
/// `guess(mid)` (see the module docs). `step` must depend on nothing but its arguments.
pub(super) fn walk<S, O>(
    n: usize,
    start: S,
    parallel_min: usize,
    guess: impl Fn(usize) -> S,
    step: impl Fn(S, usize) -> (Option<O>, S) + Sync,
) -> Vec<O>
where
    S: Copy + PartialEq + Send + Sync,
    O: Send,
{
    let serial = |from: usize, to: usize, mut state: S, out: &mut Vec<O>| {
        for j in from..to {
            let (o, next) = step(state, j);
            out.extend(o);
            state = next;
        }
        state
    };
    if !threads::PARALLEL || n < parallel_min.max(2) {
        let mut out = Vec::with_capacity(n);
        serial(0, n, start, &mut out);
        return out;
    }
    let mid = n / 2;
    let guessed = guess(mid);
    // The guessed walk of the second half, with its state before each vertex and how many
    // outputs it had by then.
    let second = || {
        let (mut out, mut states, mut counts) =
            (Vec::with_capacity(n - mid), Vec::with_capacity(n - mid), Vec::with_capacity(n - mid));
        let mut state = guessed;
        for j in mid..n {
            states.push(state);
            counts.push(out.len());
            let (o, next) = step(state, j);
            out.extend(o);
            state = next;
        }
        (out, states, counts)
    };
    let ((mut out, mut state), (spec, states, counts)) = threads::join(
        || {
            let mut out = Vec::with_capacity(n);
            let state = serial(0, mid, start, &mut out);
            (out, state)
        },
        second,
    );
    for j in mid..n {
        if state == states[j - mid] {
            out.extend(spec.into_iter().skip(counts[j - mid]));
            return out;
        }
        let (o, next) = step(state, j);
        out.extend(o);
        state = next;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prune::test_maps::Rng;

    /// A walk whose state is the last kept value: keeps item j when it differs from the state by
    /// more than a threshold (so the state depends on the whole history).
    fn keep_far(items: &[u64], parallel_min: usize) -> Vec<u64> {
        walk(
            items.len(),
            0u64,
            parallel_min,
            |mid| items[mid - 1],
            |last, j| if items[j].abs_diff(last) > 40 { (Some(items[j]), items[j]) } else { (None, last) },
        )
    }

    #[test]
    fn halves_give_the_serial_walk() {
        let mut rng = Rng(0x5eed_cafe);
        for round in 0..200 {
            let n = rng.below(3000) as usize;
            let spread = 1 + rng.below(200);
            let items: Vec<u64> = (0..n).map(|_| rng.below(spread)).collect();
            let want = keep_far(&items, usize::MAX);
            for parallel_min in [0, 2, 10, n / 2 + 1] {
                assert_eq!(keep_far(&items, parallel_min), want, "round {round}, split from {parallel_min}");
            }
        }
    }
}
