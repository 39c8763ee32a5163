//! Work buffers that live on the stack when they fit: the simulator's right-hand side and
//! torque law allocate nothing for the validated model sizes (N ≤ 8 modes per link).

/// A stack buffer of `len` zeros when it fits in `N`, else a heap one.
pub(crate) enum Scratch<const N: usize> {
    Stack([f64; N], usize),
    Heap(Vec<f64>),
}

impl<const N: usize> Scratch<N> {
    /// `len` zeros.
    pub(crate) fn new(len: usize) -> Scratch<N> {
        if len <= N {
            Scratch::Stack([0.0; N], len)
        } else {
            Scratch::Heap(vec![0.0; len])
        }
    }
    /// The buffer.
    pub(crate) fn get(&mut self) -> &mut [f64] {
        match self {
            Scratch::Stack(a, len) => &mut a[..*len],
            Scratch::Heap(v) => v,
        }
    }
}
