//! numpy broadcasting for the vectorised kernels, without copying what need not be copied.
//!
//! The arguments arrive as float64 arrays of any shape (the Python layer has already refused
//! other dtypes). [`broadcast`] finds their common shape by numpy's rules and keeps each
//! argument as a slice when it is contiguous at that shape, as one number when it has a single
//! element, and only otherwise as a copy laid out at the full shape. [`map`] then evaluates a
//! kernel over chunks of [`CHUNK`] points, every argument a slice of the chunk, and scans each
//! chunk's outputs for NaN while they are in cache: a NaN output means a bad input (or one
//! outside the kernel's domain), which the caller names from the inputs at that index.

use numpy::ndarray::{ArrayViewD, IxDyn};

/// Points per chunk: every argument's chunk stays in the first-level cache.
pub const CHUNK: usize = 2048;

/// One argument at the common shape.
enum Arg<'a> {
    /// Contiguous at the full shape.
    Slice(&'a [f64]),
    /// A copy laid out at the full shape.
    Owned(Vec<f64>),
    /// One value everywhere, with a chunk's worth of it.
    Constant(f64, Vec<f64>),
}

/// Arguments broadcast to one shape.
pub struct Args<'a> {
    /// The common shape.
    pub shape: Vec<usize>,
    names: Vec<&'static str>,
    args: Vec<Arg<'a>>,
}

/// The shape of every argument, as numpy prints it: `(3,)`, `(2, 4)`, `()`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Broadcasts `arrays` (named for messages) by numpy's rules.
pub fn broadcast<'a>(
    func: &str,
    arrays: Vec<(&'static str, ArrayViewD<'a, f64>)>,
) -> Result<Args<'a>, String> {
    let ndim = arrays.iter().map(|(_, a)| a.ndim()).max().unwrap_or(0);
    let mut shape = vec![1usize; ndim];
    for (_, a) in &arrays {
        let offset = ndim - a.ndim();
        for (k, &n) in a.shape().iter().enumerate() {
            let d = &mut shape[offset + k];
            if *d == 1 {
                *d = n;
            } else if n != 1 && n != *d {
                let shapes: Vec<String> = arrays
                    .iter()
                    .map(|(name, a)| format!("{name} {}", shape_text(a.shape())))
                    .collect();
                return Err(format!(
                    "{func}: the shapes of {} do not broadcast together",
                    shapes.join(", ")
                ));
            }
        }
    }
    let names = arrays.iter().map(|(name, _)| *name).collect();
    let args = arrays
        .into_iter()
        .map(|(_, a)| {
            if a.len() == 1 {
                let value = a.iter().next().copied().unwrap_or(f64::NAN);
                return Arg::Constant(value, Vec::new());
            }
            if a.shape() == shape.as_slice() {
                if let Some(slice) = a.to_slice() {
                    return Arg::Slice(slice);
                }
            }
            let full = a
                .broadcast(IxDyn(&shape))
                .expect("the shapes were checked to broadcast");
            Arg::Owned(full.iter().copied().collect())
        })
        .collect();
    Ok(Args { shape, names, args })
}

impl Args<'_> {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether there are no points (a zero-length axis).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value of argument `k` at flat index `i`.
    pub fn value(&self, k: usize, i: usize) -> f64 {
        match &self.args[k] {
            Arg::Slice(s) => s[i],
            Arg::Owned(v) => v[i],
            Arg::Constant(v, _) => *v,
        }
    }

    /// Number of arguments.
    pub fn count(&self) -> usize {
        self.names.len()
    }

    /// The name of argument `k`.
    pub fn name(&self, k: usize) -> &'static str {
        self.names[k]
    }

    /// Argument `k`'s value if it is one number everywhere.
    pub fn constant(&self, k: usize) -> Option<f64> {
        match &self.args[k] {
            Arg::Constant(v, _) => Some(*v),
            _ => None,
        }
    }

    /// `" at index 3"`, `" at index (1, 2)"`, or nothing for a 0-d result.
    pub fn at(&self, i: usize) -> String {
        match self.shape.len() {
            0 => String::new(),
            1 => format!(" at index {i}"),
            _ => {
                let mut rest = i;
                let mut index = vec![0; self.shape.len()];
                for (k, &n) in self.shape.iter().enumerate().rev() {
                    index[k] = rest % n.max(1);
                    rest /= n.max(1);
                }
                format!(" at index {}", shape_text(&index).replace(",)", ")"))
            }
        }
    }

    fn prepare(&mut self) {
        for arg in &mut self.args {
            if let Arg::Constant(v, buffer) = arg {
                *buffer = vec![*v; CHUNK];
            }
        }
    }

    fn chunk(&self, k: usize, start: usize, end: usize) -> &[f64] {
        match &self.args[k] {
            Arg::Slice(s) => &s[start..end],
            Arg::Owned(v) => &v[start..end],
            Arg::Constant(_, buffer) => &buffer[..end - start],
        }
    }
}

/// Evaluates `kernel` over every point, chunk by chunk, into `N_OUT` output arrays; stops at the
/// first chunk with a NaN output and returns that point's flat index.
pub fn map<const N_IN: usize, const N_OUT: usize>(
    args: &mut Args,
    kernel: impl Fn([&[f64]; N_IN], [&mut [f64]; N_OUT]),
) -> Result<[Vec<f64>; N_OUT], usize> {
    args.prepare();
    let n = args.len();
    let mut outs: [Vec<f64>; N_OUT] = core::array::from_fn(|_| vec![0.0; n]);
    let mut start = 0;
    while start < n {
        let end = (start + CHUNK).min(n);
        let inputs: [&[f64]; N_IN] = core::array::from_fn(|k| args.chunk(k, start, end));
        let mut iter = outs.iter_mut();
        let outputs: [&mut [f64]; N_OUT] =
            core::array::from_fn(|_| &mut iter.next().expect("one vector per output")[start..end]);
        kernel(inputs, outputs);
        for out in &outs {
            let chunk = &out[start..end];
            // A branch-free scan (it vectorizes); the index only when there is a NaN.
            if chunk.iter().fold(false, |any, v| any | v.is_nan()) {
                let k = chunk.iter().position(|v| v.is_nan()).unwrap_or(0);
                return Err(start + k);
            }
        }
        start = end;
    }
    Ok(outs)
}
