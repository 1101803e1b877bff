//! The robot descriptions shipped in `assets/robots/` (written by `assets/robots/generate_urdf.py`),
//! compiled into the crate so no path lookup is needed at run time.

use crate::{KinematicModel, RobotError};

/// URDF text of the Schunk SDH alone (root link `sdh_palm`).
pub const SDH_URDF: &str = include_str!("../../../assets/robots/sdh.urdf");

/// URDF text of the KUKA KR5 sixx R850 with the SDH 0.08 m beyond its flange (root `kr5_base_link`).
pub const KR5_SDH_URDF: &str = include_str!("../../../assets/robots/kr5_sixx_r850_sdh.urdf");

/// The SDH model.
pub fn sdh_model() -> Result<KinematicModel, RobotError> {
    KinematicModel::from_urdf_str(SDH_URDF, "assets/robots/sdh.urdf")
}

/// The KR5 + SDH model.
pub fn kr5_sdh_model() -> Result<KinematicModel, RobotError> {
    KinematicModel::from_urdf_str(KR5_SDH_URDF, "assets/robots/kr5_sixx_r850_sdh.urdf")
}
