//! Letters, freely reduced words, and an undoable word for depth-first search.

use std::fmt;

/// One signed crossing of one cut piece.
///
/// `obstacle` names the obstacle whose cut was crossed, `piece` the free
/// piece of that cut, counted from 0 at the bottom, and `positive` the
/// direction: `true` when the path crossed the cut from left (smaller x) to
/// right (larger x).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Letter {
    /// Index of the obstacle, in the order given to
    /// [`HomotopyContext::new`](crate::HomotopyContext::new).
    pub obstacle: u32,
    /// The free piece of the obstacle's cut, from 0 at the bottom.
    pub piece: u32,
    /// Crossed from left to right.
    pub positive: bool,
}

impl Letter {
    /// The letter `obstacle`/`piece` with the given direction.
    #[inline]
    pub const fn new(obstacle: u32, piece: u32, positive: bool) -> Self {
        Letter {
            obstacle,
            piece,
            positive,
        }
    }

    /// The same piece crossed the other way.
    #[inline]
    pub const fn inverse(self) -> Self {
        Letter {
            obstacle: self.obstacle,
            piece: self.piece,
            positive: !self.positive,
        }
    }
}

/// `a1` for obstacle 0, piece 1 crossed left to right; `b0⁻¹` for obstacle
/// 1, piece 0 crossed right to left. Obstacles are named `a`…`z`, then `aa`,
/// `ab`, … (bijective base 26), so names never run out.
impl fmt::Display for Letter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_obstacle_name(f, self.obstacle)?;
        write!(f, "{}", self.piece)?;
        if !self.positive {
            f.write_str("⁻¹")?;
        }
        Ok(())
    }
}

fn write_obstacle_name(f: &mut fmt::Formatter<'_>, obstacle: u32) -> fmt::Result {
    // Bijective base 26: 0 → a, 25 → z, 26 → aa. At most 7 letters for u32.
    let mut buf = [0u8; 8];
    let mut len = 0;
    let mut n = u64::from(obstacle) + 1;
    while n > 0 {
        n -= 1;
        buf[len] = b'a' + (n % 26) as u8;
        len += 1;
        n /= 26;
    }
    buf[..len].reverse();
    // The bytes are ASCII letters by construction.
    f.write_str(std::str::from_utf8(&buf[..len]).unwrap_or("?"))
}

/// Pushes `letter` onto a freely reduced word, cancelling it against the last
/// letter when that is its inverse. Returns whether it cancelled.
///
/// Only the adjacent pair is ever cancelled: `a b a⁻¹` stays as it is.
#[inline]
pub(crate) fn push_reduced(letters: &mut Vec<Letter>, letter: Letter) -> bool {
    if letters.last() == Some(&letter.inverse()) {
        letters.pop();
        true
    } else {
        letters.push(letter);
        false
    }
}

/// The homotopy class of a path with fixed end points: its freely reduced
/// word of signed cut crossings.
///
/// Two paths that start at the same point and end at the same point are
/// homotopic among the obstacles exactly when their signatures are equal
/// (see the crate documentation). Signatures of paths with different end
/// points are not comparable.
///
/// The word is always freely reduced: no letter is followed by its inverse.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct HomotopySignature {
    letters: Vec<Letter>,
}

impl HomotopySignature {
    /// The empty word: the class of a path that crosses no cut (net).
    #[inline]
    pub const fn trivial() -> Self {
        HomotopySignature {
            letters: Vec::new(),
        }
    }

    /// The freely reduced product of `letters`, in order.
    pub fn from_letters(letters: impl IntoIterator<Item = Letter>) -> Self {
        let mut sig = HomotopySignature::trivial();
        for l in letters {
            sig.push(l);
        }
        sig
    }

    /// The letters of the reduced word, in the order the path crosses them.
    #[inline]
    pub fn letters(&self) -> &[Letter] {
        &self.letters
    }

    /// Number of letters of the reduced word.
    #[inline]
    pub fn len(&self) -> usize {
        self.letters.len()
    }

    /// Whether the word is empty. For a closed path this means the path is
    /// contractible.
    #[inline]
    pub fn is_trivial(&self) -> bool {
        self.letters.is_empty()
    }

    /// Same as [`is_trivial`](Self::is_trivial).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.letters.is_empty()
    }

    /// Empties the word, keeping its allocation.
    #[inline]
    pub fn clear(&mut self) {
        self.letters.clear();
    }

    /// Multiplies the word by `letter` on the right, with free reduction:
    /// when the last letter is the inverse of `letter`, both go.
    #[inline]
    pub fn push(&mut self, letter: Letter) {
        push_reduced(&mut self.letters, letter);
    }

    /// Multiplies the word by `other` on the right, with free reduction at
    /// the junction. This is the signature of the concatenated path when
    /// `other`'s path starts where `self`'s ends.
    pub fn append(&mut self, other: &HomotopySignature) {
        for &l in &other.letters {
            self.push(l);
        }
    }

    /// The reduced product `self · other`; see [`append`](Self::append).
    pub fn concatenate(&self, other: &HomotopySignature) -> HomotopySignature {
        let mut out = self.clone();
        out.append(other);
        out
    }

    /// The inverse word: the signature of the reversed path.
    pub fn inverse(&self) -> HomotopySignature {
        HomotopySignature {
            // The reverse of a reduced word with every letter inverted is
            // again reduced.
            letters: self.letters.iter().rev().map(|l| l.inverse()).collect(),
        }
    }

    /// The reduced letters, mutably, for crate-internal builders that keep
    /// the word reduced themselves.
    #[inline]
    pub(crate) fn letters_mut(&mut self) -> &mut Vec<Letter> {
        &mut self.letters
    }
}

/// Space-separated letters, e.g. `a1 b0⁻¹`; the empty word is `ε`.
impl fmt::Display for HomotopySignature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.letters.is_empty() {
            return f.write_str("ε");
        }
        for (i, l) in self.letters.iter().enumerate() {
            if i > 0 {
                f.write_str(" ")?;
            }
            write!(f, "{l}")?;
        }
        Ok(())
    }
}

/// How to undo one letter push of a [`PathWord`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Undo {
    /// The push appended a letter: pop it.
    Pop,
    /// The push cancelled this letter off the end: put it back.
    Restore(Letter),
}

/// A reduced word that can be extended one path segment at a time and
/// popped back segment by segment, for depth-first path enumeration.
///
/// Free reduction makes popping non-trivial (a pushed letter may have
/// cancelled an earlier one), so every letter push is logged with how to
/// undo it. Pushing a segment ([`HomotopyContext::push_segment`]) and
/// popping it ([`PathWord::pop_segment`]) both cost O(number of cuts the
/// segment crosses), and nothing is allocated once the buffers have grown to
/// the deepest path.
///
/// [`HomotopyContext::push_segment`]: crate::HomotopyContext::push_segment
#[derive(Clone, Debug, Default)]
pub struct PathWord {
    word: HomotopySignature,
    undo: Vec<Undo>,
    /// `undo.len()` before each pushed segment.
    segment_starts: Vec<usize>,
}

impl PathWord {
    /// An empty word with no segments.
    pub fn new() -> Self {
        PathWord::default()
    }

    /// Forgets all segments, keeping the allocations.
    pub fn clear(&mut self) {
        self.word.clear();
        self.undo.clear();
        self.segment_starts.clear();
    }

    /// The current reduced word: the signature of the segments pushed so
    /// far, as a path.
    #[inline]
    pub fn signature(&self) -> &HomotopySignature {
        &self.word
    }

    /// Number of segments pushed and not popped.
    #[inline]
    pub fn segment_count(&self) -> usize {
        self.segment_starts.len()
    }

    /// Removes the last pushed segment, restoring the word it had before.
    /// Returns `false` (and does nothing) when no segment is left.
    pub fn pop_segment(&mut self) -> bool {
        let Some(start) = self.segment_starts.pop() else {
            return false;
        };
        while self.undo.len() > start {
            match self.undo.pop() {
                Some(Undo::Pop) => {
                    self.word.letters.pop();
                }
                Some(Undo::Restore(l)) => self.word.letters.push(l),
                None => break,
            }
        }
        true
    }

    /// Opens a new segment; crate-internal, used by the context.
    #[inline]
    pub(crate) fn begin_segment(&mut self) {
        self.segment_starts.push(self.undo.len());
    }

    /// Pushes one crossing of the current segment, logging its undo.
    #[inline]
    pub(crate) fn push_letter(&mut self, letter: Letter) {
        let letters = self.word.letters_mut();
        if letters.last() == Some(&letter.inverse()) {
            letters.pop();
            self.undo.push(Undo::Restore(letter.inverse()));
        } else {
            letters.push(letter);
            self.undo.push(Undo::Pop);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Letter = Letter::new(0, 0, true);
    const B: Letter = Letter::new(1, 0, true);

    #[test]
    fn regression_matching_pair_not_adjacent_is_not_cancelled() {
        // The bug: dropping any letter whose inverse occurs anywhere, which
        // turns a b a⁻¹ into b.
        let w = HomotopySignature::from_letters([A, B, A.inverse()]);
        assert_eq!(w.letters(), &[A, B, A.inverse()]);
    }

    #[test]
    fn adjacent_inverse_pairs_cancel_in_cascade() {
        let w = HomotopySignature::from_letters([A, B, B.inverse(), A.inverse(), B]);
        assert_eq!(w.letters(), &[B]);
    }

    #[test]
    fn same_piece_other_obstacle_does_not_cancel() {
        let w = HomotopySignature::from_letters([A, B.inverse()]);
        assert_eq!(w.len(), 2);
        let other_piece = Letter::new(0, 1, false);
        let w = HomotopySignature::from_letters([A, other_piece]);
        assert_eq!(w.len(), 2);
    }

    #[test]
    fn inverse_is_a_two_sided_inverse() {
        let w = HomotopySignature::from_letters([A, B, A.inverse(), B.inverse(), B.inverse()]);
        assert!(w.concatenate(&w.inverse()).is_trivial());
        assert!(w.inverse().concatenate(&w).is_trivial());
        assert_eq!(w.inverse().inverse(), w);
    }

    #[test]
    fn display_names_obstacles_in_bijective_base_26() {
        let w = HomotopySignature::from_letters([
            Letter::new(0, 1, true),
            Letter::new(1, 0, false),
            Letter::new(25, 2, true),
            Letter::new(26, 0, true),
            Letter::new(27, 3, false),
            Letter::new(26 * 27, 0, true),
        ]);
        assert_eq!(w.to_string(), "a1 b0⁻¹ z2 aa0 ab3⁻¹ aaa0");
        assert_eq!(HomotopySignature::trivial().to_string(), "ε");
        assert_eq!(Letter::new(u32::MAX, 0, true).to_string().len(), 8);
    }

    #[test]
    fn path_word_pop_restores_cancelled_letters() {
        let mut w = PathWord::new();
        w.begin_segment();
        w.push_letter(A);
        w.push_letter(B);
        w.begin_segment();
        w.push_letter(B.inverse());
        w.push_letter(A.inverse());
        w.push_letter(B);
        assert_eq!(w.signature().letters(), &[B]);
        assert!(w.pop_segment());
        assert_eq!(w.signature().letters(), &[A, B]);
        assert!(w.pop_segment());
        assert!(w.signature().is_trivial());
        assert!(!w.pop_segment());
    }
}
