//! Banded LU factorisation with partial (row) pivoting for small general banded systems, the
//! unblocked algorithm of LAPACK's `dgbtf2`/`dgbtrs` (Anderson et al., LAPACK Users' Guide,
//! 3rd ed., 1999, §5.1.4): O(n·kl·(kl+ku)) work instead of the O(n³) of dense elimination.
//!
//! Made for the column systems of the coupled film Newton step (for each circumferential
//! column the 2·ny unknowns (p_j, u_j) interleaved couple only to j±1, i.e. kl = 2, ku = 3),
//! but knows nothing of seals.
//!
//! Storage: row r keeps columns `r−kl ..= r+kl+ku` (the upper band widened by kl for the
//! fill-in of row interchanges), so `(2kl+ku+1)·n` numbers; allocated once in [`BandedLu::new`],
//! factor and solve allocate nothing.

// Index loops over band positions read clearer than iterator chains here.
#![allow(clippy::needless_range_loop)]

/// Why a banded operation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum BandedError {
    /// An entry outside the declared band, or a vector of the wrong length.
    Shape(String),
    /// A zero or non-finite pivot column: the matrix is singular (to working precision).
    Singular { column: usize },
}

impl std::fmt::Display for BandedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BandedError::Shape(m) => f.write_str(m),
            BandedError::Singular { column } => {
                write!(f, "singular banded matrix at column {column}")
            }
        }
    }
}
impl std::error::Error for BandedError {}

/// A banded matrix that is assembled, factored in place and solved.
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row width `2kl + ku + 1`.
    w: usize,
    ab: Vec<f64>,
    piv: Vec<usize>,
    factored: bool,
}

impl BandedLu {
    /// An n×n zero matrix with `kl` sub- and `ku` super-diagonals.
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let w = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            w,
            ab: vec![0.0; n * w],
            piv: vec![0; n],
            factored: false,
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    /// Reset to the zero matrix (for re-assembly).
    pub fn clear(&mut self) {
        self.ab.iter_mut().for_each(|v| *v = 0.0);
        self.factored = false;
    }

    #[inline]
    fn pos(&self, r: usize, c: usize) -> usize {
        // Valid for r−kl ≤ c ≤ r+kl+ku.
        r * self.w + (c + self.kl - r)
    }

    /// The offset of (r, c) in row r's storage, if the entry is inside the band: c − r + kl
    /// in 0 ..= kl + ku, as one unsigned comparison (a column left of the band wraps around).
    #[inline]
    fn band_offset(&self, r: usize, c: usize) -> Option<usize> {
        let d = (c + self.kl).wrapping_sub(r);
        (r < self.n && c < self.n && d <= self.kl + self.ku).then_some(d)
    }

    fn in_band(&self, r: usize, c: usize) -> bool {
        self.band_offset(r, c).is_some()
    }

    /// Add `v` to entry (r, c) of the (unfactored) matrix.
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) -> Result<(), BandedError> {
        let Some(d) = self.band_offset(r, c) else {
            return Err(self.outside(r, c));
        };
        self.ab[r * self.w + d] += v;
        self.factored = false;
        Ok(())
    }

    #[cold]
    fn outside(&self, r: usize, c: usize) -> BandedError {
        BandedError::Shape(format!(
            "entry ({r}, {c}) outside the band (n={}, kl={}, ku={})",
            self.n, self.kl, self.ku
        ))
    }

    /// Entry (r, c) of the unfactored matrix (0 outside the band).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        if self.in_band(r, c) {
            self.ab[self.pos(r, c)]
        } else {
            0.0
        }
    }

    /// Divide each row of the (unfactored) matrix and the matching entry of `b` by the row's
    /// largest magnitude, by division (as a dense row scaling `a[r][c] / d` does, so a band
    /// assembled directly gives the bits of the dense path). Rows of zeros are left alone.
    pub fn divide_rows_by_max(&mut self, b: &mut [f64]) -> Result<(), BandedError> {
        if b.len() != self.n {
            return Err(BandedError::Shape(format!(
                "right-hand side has length {}, matrix is {}×{}",
                b.len(),
                self.n,
                self.n
            )));
        }
        for (row, br) in self.ab.chunks_exact_mut(self.w).zip(b.iter_mut()) {
            // `f64::max`'s NaN rule costs a compare per entry; a NaN entry is skipped either
            // way (and then fails the solve).
            let d = row
                .iter()
                .fold(0.0f64, |m, v| if v.abs() > m { v.abs() } else { m });
            if d > 0.0 {
                row.iter_mut().for_each(|v| *v /= d);
                *br /= d;
            }
        }
        self.factored = false;
        Ok(())
    }

    /// (log10|det A|, sign of det A) from the factors of [`factor`](Self::factor): the
    /// product of U's diagonal and one sign flip per row interchange. None before factoring.
    pub fn log10_det(&self) -> Option<(f64, f64)> {
        if !self.factored {
            return None;
        }
        let (mut lg, mut sign) = (0.0f64, 1.0f64);
        for k in 0..self.n {
            let d = self.ab[self.pos(k, k)];
            lg += d.abs().log10();
            sign *= d.signum();
            if self.piv[k] != k {
                sign = -sign;
            }
        }
        Some((lg, sign))
    }

    /// LU-factor in place with partial pivoting. After an error the matrix must be re-assembled.
    pub fn factor(&mut self) -> Result<(), BandedError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        // From entry (r, c) to (r + 1, c) in the storage (`pos`).
        let down = self.w - 1;
        for k in 0..n {
            // Rows below the pivot that reach column k, and the columns k ..= k + len − 1 of
            // the pivot row: `len` entries from the diagonal.
            let below = (k + kl).min(n - 1) - k;
            let len = (k + kl + ku).min(n - 1) - k + 1;
            let kk = self.pos(k, k);
            // Column k from the diagonal down: rows k ..= k + below, `down` apart.
            let col = &self.ab[kk..];
            let mut p = 0;
            let mut best = col[0].abs();
            for i in 1..=below {
                let v = col[i * down].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return Err(BandedError::Singular { column: k });
            }
            self.piv[k] = k + p;
            if below == 0 {
                continue;
            }
            // The pivot row's segment and the rows below: each row's segment starts `down`
            // after the previous one's and is `len` ≤ `down` long (kl ≥ 1 here), so the
            // segments are disjoint.
            let (pivot, rest) = self.ab[kk..].split_at_mut(down);
            if p != 0 {
                pivot[..len].swap_with_slice(&mut rest[(p - 1) * down..][..len]);
            }
            let inv = 1.0 / pivot[0];
            let pivot = &pivot[1..len];
            for seg in rest.chunks_mut(down).take(below) {
                let f = seg[0] * inv;
                seg[0] = f;
                if f != 0.0 {
                    for (a, u) in seg[1..len].iter_mut().zip(pivot) {
                        *a -= f * u;
                    }
                }
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solve `A x = b` in place (`b` becomes x) with the factors of [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) -> Result<(), BandedError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        if b.len() != n {
            return Err(BandedError::Shape(format!(
                "right-hand side has length {}, matrix is {n}×{n}",
                b.len()
            )));
        }
        if !self.factored {
            return Err(BandedError::Shape("solve before factor".into()));
        }
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            for r in k + 1..=(k + kl).min(n.saturating_sub(1)) {
                b[r] -= self.ab[self.pos(r, k)] * bk;
            }
        }
        for r in (0..n).rev() {
            let base = self.pos(r, r);
            let m = (kl + ku).min(n - 1 - r);
            let (row, x) = (&self.ab[base + 1..=base + m], &b[r + 1..=r + m]);
            let s = row.iter().zip(x).fold(b[r], |s, (a, x)| s - a * x);
            b[r] = s / self.ab[base];
        }
        Ok(())
    }
}
