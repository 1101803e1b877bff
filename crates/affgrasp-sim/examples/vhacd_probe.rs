use affgrasp_geometry::parry_bridge::point_to_parry;
use parry3d::shape::SharedShape;
use parry3d::transformation::vhacd::VHACDParameters;
use parry3d::transformation::voxelization::FillMode;
use std::time::Instant;
fn main() {
    let dir = "/work/shared/meshes";
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().flat_map(|d| std::fs::read_dir(d.unwrap().path()).into_iter().flatten()).map(|e| e.unwrap().path()).filter(|p| p.extension().map_or(false, |e| e == "obj")).collect();
    files.sort();
    for res in [16u32, 24, 32] {
    for f in &files {
        let mesh = affgrasp_geometry::io::load_mesh(f).unwrap();
        let v: Vec<_> = mesh.vertices().iter().map(point_to_parry).collect();
        let t = Instant::now();
        let params = VHACDParameters { resolution: res, concavity: 0.02, max_convex_hulls: 16, plane_downsampling: 4, convex_hull_downsampling: 4, fill_mode: FillMode::FloodFill { detect_cavities: false }, ..Default::default() };
        let s = SharedShape::convex_decomposition_with_params(&v, mesh.faces(), &params);
        let n = s.as_compound().map_or(0, |c| c.shapes().len());
        let mp = s.mass_properties(1.0);
        println!("res {res} {:?} faces {} parts {} volume {:.6} t {:.3}s closed {} vol {:.6}", f.file_name().unwrap(), mesh.faces().len(), n, 1.0/mp.inv_mass, t.elapsed().as_secs_f64(), mesh.is_closed(), mesh.signed_volume());
    }}
}
