//! Result arrays allocated by numpy without being filled, then written in place, once, by the
//! library (no intermediate buffer, no copy, no zeroing pass): a float64 array of shape
//! `shape + (N,)` seen as rows of `N` values.

use std::mem::MaybeUninit;

use numpy::ndarray::{Dimension, IxDyn};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

/// A new C-ordered float64 array of rows of `N` values, not yet initialised. It is not
/// visible to Python until [`UninitRows::assume_init`] hands it out, so nothing else can read
/// or write it meanwhile.
pub struct UninitRows<'py, const N: usize> {
    array: Bound<'py, PyArrayDyn<f64>>,
    rows: usize,
}

impl<'py, const N: usize> UninitRows<'py, N> {
    /// An array of shape `shape + (N,)`, its values uninitialised.
    pub fn new(py: Python<'py>, shape: &[usize]) -> Self {
        // Up to four dimensions are kept inline by ndarray (no allocation).
        let mut dims = IxDyn::zeros(shape.len() + 1);
        dims.slice_mut()[..shape.len()].copy_from_slice(shape);
        dims[shape.len()] = N;
        // SAFETY: float64 elements need no destructor; the values are not read before they are
        // written (`rows_mut`, then `assume_init`).
        let array = unsafe { PyArrayDyn::<f64>::new(py, dims, false) };
        UninitRows { array, rows: shape.iter().product() }
    }

    /// The rows, to be written.
    pub fn rows_mut(&mut self) -> &mut [MaybeUninit<[f64; N]>] {
        if self.rows == 0 {
            return &mut [];
        }
        // SAFETY: numpy allocated `rows · N` contiguous float64 values (C order, a fresh array),
        // aligned for f64 and so for [f64; N]; `MaybeUninit` makes no claim about their values;
        // the array is not shared with Python or any other reference while `self` is borrowed.
        unsafe { std::slice::from_raw_parts_mut(self.array.data().cast::<MaybeUninit<[f64; N]>>(), self.rows) }
    }

    /// The array, for Python.
    ///
    /// # Safety
    ///
    /// Every row must have been written through [`UninitRows::rows_mut`].
    pub unsafe fn assume_init(self) -> Bound<'py, PyAny> {
        self.array.into_any()
    }
}
