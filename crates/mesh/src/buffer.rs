//! A mesh buffer that owns its items or borrows them from the caller for one call.

use std::borrow::Cow;
use std::fmt;
use std::ops::{Deref, DerefMut};

/// The items of one of a [`Mesh`](crate::Mesh)'s buffers: owned, as every reader makes them,
/// or borrowed from the caller's memory inside [`Mesh::with_borrowed`](crate::Mesh::with_borrowed)
/// (a numpy array whose layout is already lumen's), so that a caller's buffers are read where
/// they are instead of copied.
///
/// It reads as a slice. Writing through it (indexing, `iter_mut`, or [`Buffer::to_mut`] for
/// what only a `Vec` does) first copies a borrowed buffer into an owned one, and so does
/// `clone`: a borrowed buffer never outlives the call that lent it.
pub struct Buffer<T: 'static>(Items<T>);

enum Items<T: 'static> {
    Owned(Vec<T>),
    /// Valid only while the `with_borrowed` call that made it runs (see there).
    Borrowed(&'static [T]),
}

impl<T: Clone> Buffer<T> {
    /// The items as a `Vec`, copying them first if they are borrowed.
    pub fn to_mut(&mut self) -> &mut Vec<T> {
        if let Items::Borrowed(items) = self.0 {
            self.0 = Items::Owned(items.to_vec());
        }
        match &mut self.0 {
            Items::Owned(v) => v,
            Items::Borrowed(_) => unreachable!("made owned just above"),
        }
    }

    /// The items as a `Vec`, copied if they are borrowed.
    pub fn into_vec(self) -> Vec<T> {
        match self.0 {
            Items::Owned(v) => v,
            Items::Borrowed(items) => items.to_vec(),
        }
    }
}

impl<T> Buffer<T> {
    /// Whether the items are the caller's memory rather than lumen's own.
    pub fn is_borrowed(&self) -> bool {
        matches!(self.0, Items::Borrowed(_))
    }

    /// # Safety
    ///
    /// The result must be dropped before `items`' borrow ends, and must not be reachable
    /// from anything that outlives it except through `clone` (which copies).
    pub(crate) unsafe fn lend(items: Cow<'_, [T]>) -> Self
    where
        T: Clone,
    {
        match items {
            Cow::Owned(v) => Self(Items::Owned(v)),
            // SAFETY: the caller promises the buffer is gone before the borrow ends; every
            // way out of a `&Buffer` (deref, clone) is bounded by or copies out of it.
            Cow::Borrowed(s) => Self(Items::Borrowed(unsafe { &*(s as *const [T]) })),
        }
    }
}

impl<T> Deref for Buffer<T> {
    type Target = [T];

    #[inline]
    fn deref(&self) -> &[T] {
        match &self.0 {
            Items::Owned(v) => v,
            Items::Borrowed(s) => s,
        }
    }
}

impl<T: Clone> DerefMut for Buffer<T> {
    #[inline]
    fn deref_mut(&mut self) -> &mut [T] {
        self.to_mut()
    }
}

impl<T> From<Vec<T>> for Buffer<T> {
    fn from(v: Vec<T>) -> Self {
        Self(Items::Owned(v))
    }
}

impl<T> Default for Buffer<T> {
    fn default() -> Self {
        Self(Items::Owned(Vec::new()))
    }
}

impl<T: Clone> Clone for Buffer<T> {
    fn clone(&self) -> Self {
        Self(Items::Owned(self.to_vec()))
    }
}

impl<T: PartialEq> PartialEq for Buffer<T> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl<T: PartialEq> PartialEq<Vec<T>> for Buffer<T> {
    fn eq(&self, other: &Vec<T>) -> bool {
        **self == **other
    }
}

impl<T: fmt::Debug> fmt::Debug for Buffer<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        (**self).fmt(f)
    }
}

impl<T> FromIterator<T> for Buffer<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        Self(Items::Owned(iter.into_iter().collect()))
    }
}

impl<'a, T> IntoIterator for &'a Buffer<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<'a, T: Clone> IntoIterator for &'a mut Buffer<T> {
    type Item = &'a mut T;
    type IntoIter = std::slice::IterMut<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter_mut()
    }
}

#[cfg(test)]
mod tests {
    use std::borrow::Cow;

    use crate::Mesh;

    #[test]
    fn a_borrowed_buffer_is_read_in_place_and_copied_before_any_write() {
        let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let triangles = vec![[0, 1, 2]];
        let copy = Mesh::with_borrowed(Cow::Borrowed(&positions), Cow::Borrowed(&triangles), |m| {
            assert_eq!(m.positions.as_ptr(), positions.as_ptr());
            assert_eq!(m.triangles.as_ptr(), triangles.as_ptr());
            let mut copy = m.clone();
            assert!(!copy.positions.is_borrowed() && !copy.triangles.is_borrowed());
            copy.positions[0][0] = 5.0;
            copy.triangles.to_mut().push([2, 1, 0]);
            copy
        })
        .unwrap();
        assert_eq!(positions[0][0], 0.0);
        assert_eq!(copy.positions[0][0], 5.0);
        assert_eq!(copy.face_count(), 2);
    }

    #[test]
    fn a_borrowed_mesh_is_checked_as_a_new_one_is() {
        let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [f32::NAN, 1.0, 0.0]];
        let triangles = [[0, 1, 3]];
        let err = Mesh::with_borrowed(Cow::Borrowed(&positions), Cow::Borrowed(&triangles), |_| ())
            .unwrap_err();
        let expected = Mesh::new(positions.to_vec(), triangles.to_vec()).unwrap_err();
        assert_eq!(err.to_string(), expected.to_string());
    }
}
