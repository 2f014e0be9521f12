//! The classic washout algorithm (CWA) of the paper's appendix A: a second controller behind the
//! same motion channel as the MPMCA, for side-by-side comparison.

mod cwa_settings;

pub use cwa_settings::CwaSettings;
