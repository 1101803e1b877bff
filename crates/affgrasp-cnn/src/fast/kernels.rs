//! The two inner loops, each in a portable and an x86-64 AVX2 + FMA version.
//!
//! **conv1 cell** ([`Kernel::conv1_cell_max`]): for each conv1 output `q` of one pool1 cell,
//! `b1 + Σ_(kx,ky) T[kx][ky][pattern]`, where `pattern` is the `kernel` bits of padded input row
//! `(qx + kx, qy + ky)` from `qz` on (its occupied taps along z, read from the cell's
//! [`CellPatch`]) and `T[kx][ky][pattern]` is the
//! precomputed sum of those taps' weight columns; then the channel-wise max over the cell. One
//! table row per kernel row, no data-dependent branches, additions in increasing `(kx, ky)` order
//! in both versions, so both give bitwise the same result.
//!
//! **conv2 correction** ([`Kernel::accumulate_block`]): a small matrix product added into
//! scattered rows. For a block of up to [`BLOCK_ROWS`] (deviation row, output row) pairs and one kernel tap's
//! weight slab `w[c1][stride]`: `out[o_r][j] += Σ_c d[d_r + c] · w[c][j]`, the sum over `c` taken
//! in increasing order from 0 and then added to the output. Both implementations follow that
//! order; they differ only in that the SIMD ones fuse each multiply-add (one rounding instead of
//! two), so on one machine every result is reproducible whatever the thread count.
//!
//! The AVX-512 versions do the same with 16-lane registers (conv2: 6 rows × 64 channels).

use super::conv2::BLOCK_ROWS;

/// conv2's output rows are padded to a multiple of this many channels (one AVX-512 register).
pub(crate) const LANE_MULTIPLE: usize = 16;

/// Largest conv1 kernel the engine runs: its tap table has `kernel² · 2^kernel` rows.
pub(crate) const MAX_CONV1_KERNEL: usize = 6;

/// The occupied voxels that one pool1 cell's conv1 outputs read.
///
/// The cell pools conv1 outputs `q = origin + (dx, dy, dz)`, `d < extent`; tap `k` of output `q`
/// reads padded input voxel `q + k`. `bits[i · side_y + j]` holds, as bit `b`, padded voxel
/// `(origin_x + i, origin_y + j, origin_z + b)`, for `i < extent_x + kernel − 1`,
/// `j < side_y = extent_y + kernel − 1` and `b < extent_z + kernel − 1 ≤ 64`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CellPatch<'a> {
    pub(crate) bits: &'a [u64],
    pub(crate) side_y: usize,
    pub(crate) extent: [usize; 3],
    pub(crate) kernel: usize,
}

impl CellPatch<'_> {
    fn tap_mask(&self) -> u64 {
        (1 << self.kernel) - 1
    }

    /// For the outputs `(dx, dy, ·)`: the `(bits, table row)` of every kernel row `(kx, ky)`
    /// holding an occupied voxel, in increasing `(kx, ky)` order. An empty row would add table
    /// row 0, which is all zeros, so skipping it changes nothing.
    #[inline]
    fn live_rows(&self, dx: usize, dy: usize, live: &mut [(u64, usize); MAX_CONV1_KERNEL.pow(2)]) -> usize {
        let k = self.kernel;
        let mut count = 0;
        for kx in 0..k {
            for ky in 0..k {
                let bits = self.bits[(dx + kx) * self.side_y + dy + ky];
                if bits != 0 {
                    live[count] = (bits, (kx * k + ky) << k);
                    count += 1;
                }
            }
        }
        count
    }
}

/// Which implementation of the inner loop runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// Plain Rust, any CPU.
    Portable,
    /// x86-64 AVX2 + FMA intrinsics, 6 rows × 16 channels per register block.
    #[cfg(target_arch = "x86_64")]
    Avx2Fma,
    /// x86-64 AVX-512F intrinsics, 6 rows × 64 channels per register block.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Kernel {
    /// The fastest implementation this CPU supports.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                return Kernel::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                return Kernel::Avx2Fma;
            }
        }
        Kernel::Portable
    }

    /// Every implementation this CPU can run (for tests comparing them).
    #[cfg(test)]
    pub(crate) fn available() -> Vec<Self> {
        let mut all = vec![Kernel::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                all.push(Kernel::Avx2Fma);
            }
            if std::is_x86_feature_detected!("avx512f") {
                all.push(Kernel::Avx512);
            }
        }
        all
    }

    /// See the module documentation: the pre-ReLU max of one cell into `out` (`c1` values).
    /// `table` is `[kx][ky][pattern][c1]` with `2^kernel` patterns.
    pub(crate) fn conv1_cell_max(self, cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32], scratch: &mut Vec<f32>) {
        let (c1, k) = (bias.len(), cell.kernel);
        assert!(k <= MAX_CONV1_KERNEL && cell.extent[2] + k - 1 <= 64);
        assert!(out.len() == c1 && table.len() == ((k * k) << k) * c1);
        assert!(cell.side_y == cell.extent[1] + k - 1);
        assert!(cell.bits.len() >= (cell.extent[0] + k - 1) * cell.side_y);
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `detect` chose this variant only where the CPU has AVX-512F; the assertions
            // above bound every access.
            Kernel::Avx512 if c1.is_multiple_of(16) && c1 <= 64 => unsafe {
                match c1 / 16 {
                    1 => avx512::conv1_cell_max::<1>(cell, table, bias, out),
                    2 => avx512::conv1_cell_max::<2>(cell, table, bias, out),
                    3 => avx512::conv1_cell_max::<3>(cell, table, bias, out),
                    _ => avx512::conv1_cell_max::<4>(cell, table, bias, out),
                }
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above (AVX-512F CPUs also have AVX2 and FMA).
            Kernel::Avx2Fma | Kernel::Avx512 if c1.is_multiple_of(8) && c1 <= 32 => unsafe {
                match c1 / 8 {
                    1 => avx2::conv1_cell_max::<1>(cell, table, bias, out),
                    2 => avx2::conv1_cell_max::<2>(cell, table, bias, out),
                    3 => avx2::conv1_cell_max::<3>(cell, table, bias, out),
                    _ => avx2::conv1_cell_max::<4>(cell, table, bias, out),
                }
            },
            _ => portable_conv1_cell_max(cell, table, bias, out, scratch),
        }
    }

    /// See the module documentation. `stride` is a multiple of [`LANE_MULTIPLE`].
    pub(crate) fn accumulate_block(
        self,
        deviation: &[f32],
        c1: usize,
        block: &[(usize, usize)],
        slab: &[f32],
        stride: usize,
        out: &mut [f32],
    ) {
        assert!(block.len() <= BLOCK_ROWS && stride.is_multiple_of(LANE_MULTIPLE) && slab.len() == c1 * stride);
        for &(d, o) in block {
            assert!(d + c1 <= deviation.len() && o + stride <= out.len(), "block row outside its buffer");
        }
        match self {
            Kernel::Portable => portable(deviation, c1, block, slab, stride, out),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `detect` chose this variant only where the CPU has AVX2 and FMA, and the
            // assertions above keep every access in bounds.
            Kernel::Avx2Fma => unsafe { avx2::accumulate_block(deviation, c1, block, slab, stride, out) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above; `detect` chose this variant only where the CPU has AVX-512F.
            Kernel::Avx512 => unsafe { avx512::accumulate_block(deviation, c1, block, slab, stride, out) },
        }
    }
}

fn portable_conv1_cell_max(cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32], value: &mut Vec<f32>) {
    let (c1, mask) = (bias.len(), cell.tap_mask());
    let mut live = [(0, 0); MAX_CONV1_KERNEL.pow(2)];
    out.fill(f32::NEG_INFINITY);
    value.resize(c1, 0.0);
    for dx in 0..cell.extent[0] {
        for dy in 0..cell.extent[1] {
            let count = cell.live_rows(dx, dy, &mut live);
            for dz in 0..cell.extent[2] {
                value.copy_from_slice(bias);
                for &(bits, table_row) in &live[..count] {
                    let pattern = ((bits >> dz) & mask) as usize;
                    let t = &table[(table_row + pattern) * c1..][..c1];
                    value.iter_mut().zip(t).for_each(|(v, &t)| *v += t);
                }
                out.iter_mut().zip(value.iter()).for_each(|(o, &v)| *o = o.max(v));
            }
        }
    }
}

fn portable(deviation: &[f32], c1: usize, block: &[(usize, usize)], slab: &[f32], stride: usize, out: &mut [f32]) {
    for &(d, o) in block {
        let row = &deviation[d..d + c1];
        for lane0 in (0..stride).step_by(8) {
            let mut acc = [0.0f32; 8];
            for (c, &dv) in row.iter().enumerate() {
                let w = &slab[c * stride + lane0..c * stride + lane0 + 8];
                acc.iter_mut().zip(w).for_each(|(a, &w)| *a += dv * w);
            }
            out[o + lane0..o + lane0 + 8].iter_mut().zip(acc).for_each(|(t, a)| *t += a);
        }
    }
}

#[cfg(target_arch = "x86_64")]
// Register arrays are indexed in lockstep (`acc[r][j]`, `w[j]`); index loops say that best.
#[allow(clippy::needless_range_loop)]
mod avx2 {
    use super::{CellPatch, MAX_CONV1_KERNEL};
    use std::arch::x86_64::*;

    /// `V` = c1 / 8 vectors per channel row, kept in registers.
    ///
    /// # Safety
    /// The CPU must support AVX2; the caller's assertions must hold (`table` =
    /// `[k²·2^k][8V]`, `bias` and `out` of length 8V, `cell.bits` covering the cell).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn conv1_cell_max<const V: usize>(cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32]) {
        let (mask, c1) = (cell.tap_mask(), 8 * V);
        let tp = table.as_ptr();
        let mut live = [(0, 0); MAX_CONV1_KERNEL.pow(2)];
        // SAFETY (whole body): table offsets are below k²·2^k·c1 by construction; bias and out
        // hold c1 values (the caller's assertions).
        unsafe {
            let mut b = [_mm256_setzero_ps(); V];
            let mut best = [_mm256_set1_ps(f32::NEG_INFINITY); V];
            for j in 0..V {
                b[j] = _mm256_loadu_ps(bias.as_ptr().add(8 * j));
            }
            for dx in 0..cell.extent[0] {
                for dy in 0..cell.extent[1] {
                    let count = cell.live_rows(dx, dy, &mut live);
                    let mut dz = 0;
                    // 2 outputs at once: independent sums hide the addition latency.
                    while dz + 2 <= cell.extent[2] {
                        let mut v = [b; 2];
                        for &(bits, table_row) in &live[..count] {
                            for (p, vp) in v.iter_mut().enumerate() {
                                let t = tp.add((table_row + ((bits >> (dz + p)) & mask) as usize) * c1);
                                for j in 0..V {
                                    vp[j] = _mm256_add_ps(vp[j], _mm256_loadu_ps(t.add(8 * j)));
                                }
                            }
                        }
                        for vp in &v {
                            for j in 0..V {
                                best[j] = _mm256_max_ps(best[j], vp[j]);
                            }
                        }
                        dz += 2;
                    }
                    for dz in dz..cell.extent[2] {
                        let mut v = b;
                        for &(bits, table_row) in &live[..count] {
                            let t = tp.add((table_row + ((bits >> dz) & mask) as usize) * c1);
                            for j in 0..V {
                                v[j] = _mm256_add_ps(v[j], _mm256_loadu_ps(t.add(8 * j)));
                            }
                        }
                        for j in 0..V {
                            best[j] = _mm256_max_ps(best[j], v[j]);
                        }
                    }
                }
            }
            for j in 0..V {
                _mm256_storeu_ps(out.as_mut_ptr().add(8 * j), best[j]);
            }
        }
    }

    /// # Safety
    /// The CPU must support AVX2 and FMA; every `(d, o)` must satisfy `d + c1 <= deviation.len()`
    /// and `o + stride <= out.len()`, `slab.len() == c1 * stride`, `stride % 8 == 0`.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn accumulate_block(
        deviation: &[f32],
        c1: usize,
        block: &[(usize, usize)],
        slab: &[f32],
        stride: usize,
        out: &mut [f32],
    ) {
        let mut d = [0usize; 6];
        let mut o = [0usize; 6];
        for (r, &(dr, or)) in block.iter().enumerate() {
            d[r] = dr;
            o[r] = or;
        }
        let (dp, wp, op) = (deviation.as_ptr(), slab.as_ptr(), out.as_mut_ptr());
        // SAFETY: forwarded from this function's contract.
        unsafe {
            match block.len() {
                1 => rows::<1>(dp, &d, wp, c1, stride, op, &o),
                2 => rows::<2>(dp, &d, wp, c1, stride, op, &o),
                3 => rows::<3>(dp, &d, wp, c1, stride, op, &o),
                4 => rows::<4>(dp, &d, wp, c1, stride, op, &o),
                5 => rows::<5>(dp, &d, wp, c1, stride, op, &o),
                6 => rows::<6>(dp, &d, wp, c1, stride, op, &o),
                _ => {}
            }
        }
    }

    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn rows<const R: usize>(dp: *const f32, d: &[usize; 6], wp: *const f32, c1: usize, stride: usize, op: *mut f32, o: &[usize; 6]) {
        // SAFETY (whole body): offsets stay within the bounds the caller guarantees.
        unsafe {
            let mut lane0 = 0;
            while lane0 + 16 <= stride {
                let mut acc = [[_mm256_setzero_ps(); 2]; R];
                for c in 0..c1 {
                    let w0 = _mm256_loadu_ps(wp.add(c * stride + lane0));
                    let w1 = _mm256_loadu_ps(wp.add(c * stride + lane0 + 8));
                    for r in 0..R {
                        let dv = _mm256_broadcast_ss(&*dp.add(d[r] + c));
                        acc[r][0] = _mm256_fmadd_ps(dv, w0, acc[r][0]);
                        acc[r][1] = _mm256_fmadd_ps(dv, w1, acc[r][1]);
                    }
                }
                for r in 0..R {
                    let t = op.add(o[r] + lane0);
                    _mm256_storeu_ps(t, _mm256_add_ps(_mm256_loadu_ps(t), acc[r][0]));
                    _mm256_storeu_ps(t.add(8), _mm256_add_ps(_mm256_loadu_ps(t.add(8)), acc[r][1]));
                }
                lane0 += 16;
            }
            if lane0 < stride {
                let mut acc = [_mm256_setzero_ps(); R];
                for c in 0..c1 {
                    let w0 = _mm256_loadu_ps(wp.add(c * stride + lane0));
                    for r in 0..R {
                        acc[r] = _mm256_fmadd_ps(_mm256_broadcast_ss(&*dp.add(d[r] + c)), w0, acc[r]);
                    }
                }
                for r in 0..R {
                    let t = op.add(o[r] + lane0);
                    _mm256_storeu_ps(t, _mm256_add_ps(_mm256_loadu_ps(t), acc[r]));
                }
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
// Register arrays are indexed in lockstep (`acc[r][j]`, `w[j]`); index loops say that best.
#[allow(clippy::needless_range_loop)]
mod avx512 {
    use super::{CellPatch, MAX_CONV1_KERNEL};
    use std::arch::x86_64::*;

    /// `V` = c1 / 16 vectors per channel row, kept in registers.
    ///
    /// # Safety
    /// The CPU must support AVX-512F; the caller's assertions must hold (`table` =
    /// `[k²·2^k][16V]`, `bias` and `out` of length 16V, `cell.bits` covering the cell).
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn conv1_cell_max<const V: usize>(cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32]) {
        let (mask, c1) = (cell.tap_mask(), 16 * V);
        let tp = table.as_ptr();
        let mut live = [(0, 0); MAX_CONV1_KERNEL.pow(2)];
        // SAFETY (whole body): table offsets are below k²·2^k·c1 by construction; bias and out
        // hold c1 values (the caller's assertions).
        unsafe {
            let mut b = [_mm512_setzero_ps(); V];
            let mut best = [_mm512_set1_ps(f32::NEG_INFINITY); V];
            for j in 0..V {
                b[j] = _mm512_loadu_ps(bias.as_ptr().add(16 * j));
            }
            for dx in 0..cell.extent[0] {
                for dy in 0..cell.extent[1] {
                    let count = cell.live_rows(dx, dy, &mut live);
                    let mut dz = 0;
                    // 4 outputs at once: independent sums hide the addition latency.
                    while dz + 4 <= cell.extent[2] {
                        let mut v = [b; 4];
                        for &(bits, table_row) in &live[..count] {
                            for (p, vp) in v.iter_mut().enumerate() {
                                let t = tp.add((table_row + ((bits >> (dz + p)) & mask) as usize) * c1);
                                for j in 0..V {
                                    vp[j] = _mm512_add_ps(vp[j], _mm512_loadu_ps(t.add(16 * j)));
                                }
                            }
                        }
                        for vp in &v {
                            for j in 0..V {
                                best[j] = _mm512_max_ps(best[j], vp[j]);
                            }
                        }
                        dz += 4;
                    }
                    for dz in dz..cell.extent[2] {
                        let mut v = b;
                        for &(bits, table_row) in &live[..count] {
                            let t = tp.add((table_row + ((bits >> dz) & mask) as usize) * c1);
                            for j in 0..V {
                                v[j] = _mm512_add_ps(v[j], _mm512_loadu_ps(t.add(16 * j)));
                            }
                        }
                        for j in 0..V {
                            best[j] = _mm512_max_ps(best[j], v[j]);
                        }
                    }
                }
            }
            for j in 0..V {
                _mm512_storeu_ps(out.as_mut_ptr().add(16 * j), best[j]);
            }
        }
    }

    /// # Safety
    /// The CPU must support AVX-512F; every `(d, o)` must satisfy `d + c1 <= deviation.len()`
    /// and `o + stride <= out.len()`, `slab.len() == c1 * stride`, `stride % 16 == 0`.
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn accumulate_block(
        deviation: &[f32],
        c1: usize,
        block: &[(usize, usize)],
        slab: &[f32],
        stride: usize,
        out: &mut [f32],
    ) {
        let mut d = [0usize; 6];
        let mut o = [0usize; 6];
        for (r, &(dr, or)) in block.iter().enumerate() {
            d[r] = dr;
            o[r] = or;
        }
        let (dp, wp, op) = (deviation.as_ptr(), slab.as_ptr(), out.as_mut_ptr());
        // SAFETY: forwarded from this function's contract.
        unsafe {
            match block.len() {
                1 => rows::<1>(dp, &d, wp, c1, stride, op, &o),
                2 => rows::<2>(dp, &d, wp, c1, stride, op, &o),
                3 => rows::<3>(dp, &d, wp, c1, stride, op, &o),
                4 => rows::<4>(dp, &d, wp, c1, stride, op, &o),
                5 => rows::<5>(dp, &d, wp, c1, stride, op, &o),
                6 => rows::<6>(dp, &d, wp, c1, stride, op, &o),
                _ => {}
            }
        }
    }

    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn rows<const R: usize>(dp: *const f32, d: &[usize; 6], wp: *const f32, c1: usize, stride: usize, op: *mut f32, o: &[usize; 6]) {
        // SAFETY (whole body): offsets stay within the bounds the caller guarantees.
        unsafe {
            let mut lane0 = 0;
            while lane0 + 64 <= stride {
                let mut acc = [[_mm512_setzero_ps(); 4]; R];
                for c in 0..c1 {
                    let w = wp.add(c * stride + lane0);
                    let wv = [_mm512_loadu_ps(w), _mm512_loadu_ps(w.add(16)), _mm512_loadu_ps(w.add(32)), _mm512_loadu_ps(w.add(48))];
                    for r in 0..R {
                        let dv = _mm512_set1_ps(*dp.add(d[r] + c));
                        for j in 0..4 {
                            acc[r][j] = _mm512_fmadd_ps(dv, wv[j], acc[r][j]);
                        }
                    }
                }
                for r in 0..R {
                    let t = op.add(o[r] + lane0);
                    for j in 0..4 {
                        _mm512_storeu_ps(t.add(16 * j), _mm512_add_ps(_mm512_loadu_ps(t.add(16 * j)), acc[r][j]));
                    }
                }
                lane0 += 64;
            }
            while lane0 < stride {
                let mut acc = [_mm512_setzero_ps(); R];
                for c in 0..c1 {
                    let w0 = _mm512_loadu_ps(wp.add(c * stride + lane0));
                    for r in 0..R {
                        acc[r] = _mm512_fmadd_ps(_mm512_set1_ps(*dp.add(d[r] + c)), w0, acc[r]);
                    }
                }
                for r in 0..R {
                    let t = op.add(o[r] + lane0);
                    _mm512_storeu_ps(t, _mm512_add_ps(_mm512_loadu_ps(t), acc[r]));
                }
                lane0 += 16;
            }
        }
    }
}
