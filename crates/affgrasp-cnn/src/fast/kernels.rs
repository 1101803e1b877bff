//! The two inner loops, each in a portable version and two x86-64 SIMD versions (AVX2 + FMA with
//! 8-lane registers, AVX-512F with 16-lane registers).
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
//! Both SIMD versions are one algorithm, written once in the macro `simd_kernels!` and
//! instantiated for each register type. They differ in register width and in how much they keep
//! in flight (conv1: 2 or 4 outputs summed side by side; conv2: 6 rows × 16 or 6 rows × 64
//! channels), neither of which changes any result.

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
            Kernel::Avx512 if avx512::holds_row_in_registers(c1) => unsafe { avx512::conv1_cell_max(cell, table, bias, out) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above (AVX-512F CPUs also have AVX2 and FMA).
            Kernel::Avx2Fma | Kernel::Avx512 if avx2::holds_row_in_registers(c1) => unsafe { avx2::conv1_cell_max(cell, table, bias, out) },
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

/// Writes one SIMD module, `mod $name`, holding `conv1_cell_max` and `accumulate_block` for one
/// x86-64 register type: the target features to compile for, the register type and its lane count,
/// how many conv1 outputs are summed side by side and how many registers of channels one conv2 row
/// keeps in its main loop, and the intrinsics that load, store, add, max, fuse a multiply-add,
/// broadcast one value and zero a register.
#[cfg(target_arch = "x86_64")]
macro_rules! simd_kernels {
    (
        mod $name:ident {
            features: $features:literal,
            register: $register:ty,
            lanes: $lanes:literal,
            conv1_outputs_at_once: $outputs_at_once:literal,
            conv2_registers_per_row: $registers_per_row:literal,
            load: $load:ident,
            store: $store:ident,
            add: $add:ident,
            max: $max:ident,
            fmadd: $fmadd:ident,
            splat: $splat:ident,
            zero: $zero:ident $(,)?
        }
    ) => {
        // Register arrays are indexed in lockstep (`acc[r][j]`, `w[j]`); index loops say that best.
        #[allow(clippy::needless_range_loop)]
        mod $name {
            use super::{CellPatch, BLOCK_ROWS, MAX_CONV1_KERNEL};
            use std::arch::x86_64::*;

            /// `f32` values per register.
            const LANES: usize = $lanes;
            /// Most registers one conv1 channel row may take (the cases `conv1_cell_max` instantiates).
            const MAX_ROW_REGISTERS: usize = 4;
            /// conv1 outputs summed side by side: independent sums hide the addition latency.
            const OUTPUTS_AT_ONCE: usize = $outputs_at_once;
            /// Registers of channels one conv2 row keeps per main-loop step.
            const REGISTERS_PER_ROW: usize = $registers_per_row;

            /// Whether `conv1_cell_max` takes `c1` channels: a whole number of registers, at most
            /// [`MAX_ROW_REGISTERS`].
            pub(super) fn holds_row_in_registers(c1: usize) -> bool {
                c1.is_multiple_of(LANES) && c1 <= MAX_ROW_REGISTERS * LANES
            }

            /// The pre-ReLU max of one cell (see the module documentation of `kernels`), with the
            /// channel row kept in `c1 / LANES` registers.
            ///
            /// # Safety
            /// The CPU must support this module's target features; `holds_row_in_registers(c1)`
            /// and the caller's assertions must hold (`table` = `[k²·2^k][c1]`, `bias` and `out`
            /// of length `c1`, `cell.bits` covering the cell).
            #[target_feature(enable = $features)]
            pub(super) unsafe fn conv1_cell_max(cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32]) {
                // SAFETY: forwarded from this function's contract.
                unsafe {
                    match bias.len() / LANES {
                        1 => conv1_cell_max_in::<1>(cell, table, bias, out),
                        2 => conv1_cell_max_in::<2>(cell, table, bias, out),
                        3 => conv1_cell_max_in::<3>(cell, table, bias, out),
                        _ => conv1_cell_max_in::<4>(cell, table, bias, out),
                    }
                }
            }

            /// [`conv1_cell_max`] with `V` = c1 / LANES registers per channel row.
            ///
            /// # Safety
            /// As for [`conv1_cell_max`], with `c1 == V · LANES`.
            #[target_feature(enable = $features)]
            #[inline]
            unsafe fn conv1_cell_max_in<const V: usize>(cell: &CellPatch, table: &[f32], bias: &[f32], out: &mut [f32]) {
                let (mask, c1) = (cell.tap_mask(), LANES * V);
                let tp = table.as_ptr();
                let mut live = [(0, 0); MAX_CONV1_KERNEL.pow(2)];
                // SAFETY (whole body): table offsets are below k²·2^k·c1 by construction; bias and out
                // hold c1 values (the caller's assertions).
                unsafe {
                    let mut b: [$register; V] = [$zero(); V];
                    let mut best: [$register; V] = [$splat(f32::NEG_INFINITY); V];
                    for j in 0..V {
                        b[j] = $load(bias.as_ptr().add(LANES * j));
                    }
                    for dx in 0..cell.extent[0] {
                        for dy in 0..cell.extent[1] {
                            let count = cell.live_rows(dx, dy, &mut live);
                            let mut dz = 0;
                            while dz + OUTPUTS_AT_ONCE <= cell.extent[2] {
                                let mut v = [b; OUTPUTS_AT_ONCE];
                                for &(bits, table_row) in &live[..count] {
                                    for (p, vp) in v.iter_mut().enumerate() {
                                        let t = tp.add((table_row + ((bits >> (dz + p)) & mask) as usize) * c1);
                                        for j in 0..V {
                                            vp[j] = $add(vp[j], $load(t.add(LANES * j)));
                                        }
                                    }
                                }
                                for vp in &v {
                                    for j in 0..V {
                                        best[j] = $max(best[j], vp[j]);
                                    }
                                }
                                dz += OUTPUTS_AT_ONCE;
                            }
                            for dz in dz..cell.extent[2] {
                                let mut v = b;
                                for &(bits, table_row) in &live[..count] {
                                    let t = tp.add((table_row + ((bits >> dz) & mask) as usize) * c1);
                                    for j in 0..V {
                                        v[j] = $add(v[j], $load(t.add(LANES * j)));
                                    }
                                }
                                for j in 0..V {
                                    best[j] = $max(best[j], v[j]);
                                }
                            }
                        }
                    }
                    for j in 0..V {
                        $store(out.as_mut_ptr().add(LANES * j), best[j]);
                    }
                }
            }

            /// The conv2 correction of one block (see the module documentation of `kernels`).
            ///
            /// # Safety
            /// The CPU must support this module's target features; `block.len() <= BLOCK_ROWS`,
            /// every `(d, o)` must satisfy `d + c1 <= deviation.len()` and `o + stride <= out.len()`,
            /// `slab.len() == c1 * stride`, and `stride` must be a multiple of `LANES`.
            #[target_feature(enable = $features)]
            pub(super) unsafe fn accumulate_block(
                deviation: &[f32],
                c1: usize,
                block: &[(usize, usize)],
                slab: &[f32],
                stride: usize,
                out: &mut [f32],
            ) {
                let mut d = [0usize; BLOCK_ROWS];
                let mut o = [0usize; BLOCK_ROWS];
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

            /// [`accumulate_block`] for a block of `R` rows: [`REGISTERS_PER_ROW`] registers of
            /// channels at a time, then the rest one register at a time.
            ///
            /// # Safety
            /// As for [`accumulate_block`], for the first `R` entries of `d` and `o`.
            #[target_feature(enable = $features)]
            #[inline]
            unsafe fn rows<const R: usize>(
                dp: *const f32,
                d: &[usize; BLOCK_ROWS],
                wp: *const f32,
                c1: usize,
                stride: usize,
                op: *mut f32,
                o: &[usize; BLOCK_ROWS],
            ) {
                // SAFETY (whole body): offsets stay within the bounds the caller guarantees.
                unsafe {
                    let mut lane0 = 0;
                    while lane0 + REGISTERS_PER_ROW * LANES <= stride {
                        let mut acc: [[$register; REGISTERS_PER_ROW]; R] = [[$zero(); REGISTERS_PER_ROW]; R];
                        for c in 0..c1 {
                            let w = wp.add(c * stride + lane0);
                            let mut wv: [$register; REGISTERS_PER_ROW] = [$zero(); REGISTERS_PER_ROW];
                            for j in 0..REGISTERS_PER_ROW {
                                wv[j] = $load(w.add(LANES * j));
                            }
                            for r in 0..R {
                                let dv = $splat(*dp.add(d[r] + c));
                                for j in 0..REGISTERS_PER_ROW {
                                    acc[r][j] = $fmadd(dv, wv[j], acc[r][j]);
                                }
                            }
                        }
                        for r in 0..R {
                            let t = op.add(o[r] + lane0);
                            for j in 0..REGISTERS_PER_ROW {
                                $store(t.add(LANES * j), $add($load(t.add(LANES * j)), acc[r][j]));
                            }
                        }
                        lane0 += REGISTERS_PER_ROW * LANES;
                    }
                    while lane0 < stride {
                        let mut acc: [$register; R] = [$zero(); R];
                        for c in 0..c1 {
                            let w0 = $load(wp.add(c * stride + lane0));
                            for r in 0..R {
                                acc[r] = $fmadd($splat(*dp.add(d[r] + c)), w0, acc[r]);
                            }
                        }
                        for r in 0..R {
                            let t = op.add(o[r] + lane0);
                            $store(t, $add($load(t), acc[r]));
                        }
                        lane0 += LANES;
                    }
                }
            }
        }
    };
}

// `accumulate_block` instantiates `rows::<R>` for R = 1..=6.
const _: () = assert!(BLOCK_ROWS == 6);

#[cfg(target_arch = "x86_64")]
simd_kernels! {
    mod avx2 {
        features: "avx2,fma",
        register: __m256,
        lanes: 8,
        conv1_outputs_at_once: 2,
        conv2_registers_per_row: 2,
        load: _mm256_loadu_ps,
        store: _mm256_storeu_ps,
        add: _mm256_add_ps,
        max: _mm256_max_ps,
        fmadd: _mm256_fmadd_ps,
        splat: _mm256_set1_ps,
        zero: _mm256_setzero_ps,
    }
}

#[cfg(target_arch = "x86_64")]
simd_kernels! {
    mod avx512 {
        features: "avx512f",
        register: __m512,
        lanes: 16,
        conv1_outputs_at_once: 4,
        conv2_registers_per_row: 4,
        load: _mm512_loadu_ps,
        store: _mm512_storeu_ps,
        add: _mm512_add_ps,
        max: _mm512_max_ps,
        fmadd: _mm512_fmadd_ps,
        splat: _mm512_set1_ps,
        zero: _mm512_setzero_ps,
    }
}
