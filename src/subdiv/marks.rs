//! Per-thread arrays of marks, one per vertex, all [`Marks::NONE`] between uses.
//!
//! Parallel builders that need an O(1) "where is vertex `v` in what I am building" lookup
//! (the merge of stencil rows, the gathering of face hulls) keep an array as large as the
//! vertices. Parallel iteration starts a task per piece of work it splits off, dozens per
//! level; filling a fresh array for each (and, on a large mesh, faulting its pages in) cost
//! a twentieth of a level-1 stencil table on two threads.
//! A task's array is therefore taken from its thread and given back when the task ends.

use std::cell::RefCell;
use std::ops::{Deref, DerefMut};

std::thread_local! {
    /// The array the thread's last task gave back.
    static FREE: RefCell<Vec<u32>> = const { RefCell::new(Vec::new()) };
}

/// At least `n` marks, all [`Marks::NONE`]; whoever sets a mark clears it before the next use
/// and before dropping (the array goes back to the thread).
pub(crate) struct Marks(Vec<u32>);

impl Marks {
    /// An absent mark.
    pub(crate) const NONE: u32 = u32::MAX;

    /// The thread's array, grown to `n` marks when shorter.
    pub(crate) fn take(n: usize) -> Marks {
        let mut marks = FREE.with(|f| std::mem::take(&mut *f.borrow_mut()));
        if marks.len() < n {
            marks.resize(n, Marks::NONE);
        }
        Marks(marks)
    }
}

impl Deref for Marks {
    type Target = [u32];
    fn deref(&self) -> &[u32] {
        &self.0
    }
}

impl DerefMut for Marks {
    fn deref_mut(&mut self) -> &mut [u32] {
        &mut self.0
    }
}

impl Drop for Marks {
    /// Gives the array back to the thread, unless a panic cut a use short (marks may be
    /// left set); the larger array is kept.
    fn drop(&mut self) {
        if std::thread::panicking() {
            return;
        }
        let marks = std::mem::take(&mut self.0);
        FREE.with(|f| {
            let mut f = f.borrow_mut();
            if marks.len() > f.len() {
                *f = marks;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::Marks;

    #[test]
    fn marks_come_back_cleared_and_grown() {
        let mut a = Marks::take(8);
        assert!(a.len() >= 8 && a.iter().all(|&m| m == Marks::NONE));
        a[3] = 7;
        a[3] = Marks::NONE;
        drop(a);
        let b = Marks::take(20);
        assert!(b.len() >= 20 && b.iter().all(|&m| m == Marks::NONE));
        // Taken while another use holds the thread's array: a fresh one.
        let c = Marks::take(4);
        assert!(c.len() >= 4 && c.iter().all(|&m| m == Marks::NONE));
    }
}
