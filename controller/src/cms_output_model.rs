//! The CMS kinematics (crate `models`, module `models::cms`) as the controller's output model.

use models::cms::Cms;

use crate::dims::{AxisVector, OutputVector};
use crate::output_model::{OutputJacobians, OutputModel};

impl OutputModel for Cms {
    fn output_jacobians(
        &self,
        q: &AxisVector,
        qd: &AxisVector,
        qdd: &AxisVector,
    ) -> OutputJacobians {
        let j = Cms::output_jacobians(self, q, qd, qdd);
        OutputJacobians {
            y: j.y,
            dy_dq: j.dy_dq,
            dy_dqd: j.dy_dqd,
            dy_dqdd: j.dy_dqdd,
        }
    }

    fn output(&self, q: &AxisVector, qd: &AxisVector, qdd: &AxisVector) -> OutputVector {
        Cms::output(self, q, qd, qdd)
    }
}
