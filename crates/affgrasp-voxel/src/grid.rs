use crate::GRID;

/// A binary `GRID³` occupancy grid, C order `[x][y][z]` (see the crate docs).
#[derive(Clone, PartialEq, Eq)]
pub struct VoxelGrid {
    cells: Vec<u8>,
}

impl std::fmt::Debug for VoxelGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "VoxelGrid({} occupied)", self.occupied_count())
    }
}

impl Default for VoxelGrid {
    fn default() -> Self {
        Self::empty()
    }
}

impl VoxelGrid {
    /// A grid with no occupied voxel.
    pub fn empty() -> Self {
        Self { cells: vec![0; GRID * GRID * GRID] }
    }

    /// Wraps 0/1 cells in `[x][y][z]` order; `None` when the length is not `GRID³` or a cell is
    /// neither 0 nor 1.
    pub fn from_cells(cells: Vec<u8>) -> Option<Self> {
        (cells.len() == GRID * GRID * GRID && cells.iter().all(|&c| c <= 1)).then_some(Self { cells })
    }

    /// Flat index of voxel `v`.
    pub fn index(v: [usize; 3]) -> usize {
        (v[0] * GRID + v[1]) * GRID + v[2]
    }

    /// Voxel of flat index `i`.
    pub fn voxel(i: usize) -> [usize; 3] {
        [i / (GRID * GRID), (i / GRID) % GRID, i % GRID]
    }

    /// Whether voxel `v` is occupied.
    pub fn get(&self, v: [usize; 3]) -> bool {
        self.cells[Self::index(v)] != 0
    }

    /// Marks voxel `v` occupied.
    pub fn set(&mut self, v: [usize; 3]) {
        self.cells[Self::index(v)] = 1;
    }

    /// The 0/1 cells, `GRID³` long.
    pub fn cells(&self) -> &[u8] {
        &self.cells
    }

    /// Number of occupied voxels.
    pub fn occupied_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c != 0).count()
    }

    /// Iterator over occupied voxels.
    pub fn occupied(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        self.cells.iter().enumerate().filter(|(_, &c)| c != 0).map(|(i, _)| Self::voxel(i))
    }

    /// The grid turned by `turns` quarter turns (90° each, counter-clockwise seen from +z) about
    /// the vertical axis through its centre: voxel `(x, y, z)` of one turn moves to
    /// `(GRID-1-y, x, z)`. The grid of a voxelized cloud is centred on the cloud's box, whose x and
    /// y sides swap under a quarter turn, so this is exactly the grid of the turned cloud.
    pub fn quarter_turns(&self, turns: u32) -> Self {
        let mut turned = Self::empty();
        for mut v in self.occupied() {
            for _ in 0..turns % 4 {
                v = [GRID - 1 - v[1], v[0], v[2]];
            }
            turned.set(v);
        }
        turned
    }

    /// Number of cells (always `GRID³`).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when no voxel is occupied.
    pub fn is_empty(&self) -> bool {
        self.cells.iter().all(|&c| c == 0)
    }
}
