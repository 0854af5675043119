//! A non-allocating read-only view of one vehicle of a running simulation.
use super::builder::{ChannelId, Quantity, VehicleModel};
use crate::outputs::Kin;
use crate::state::{ContactState, VehicleState};

/// One vehicle's response: its averaged motion, DOFs, wheel forces and channels.
#[derive(Debug, Clone, Copy)]
pub struct VehicleView<'a> {
    model: &'a VehicleModel,
    state: &'a VehicleState,
    /// The vehicle's contacts: per wheel, vertical then longitudinal.
    contacts: &'a [ContactState],
}

impl<'a> VehicleView<'a> {
    pub(crate) fn new(
        model: &'a VehicleModel,
        state: &'a VehicleState,
        contacts: &'a [ContactState],
    ) -> Self {
        VehicleView {
            model,
            state,
            contacts,
        }
    }

    /// The assembled vehicle (kind, DOF names, wheels, channels).
    pub fn model(&self) -> &'a VehicleModel {
        self.model
    }

    /// First-axle position x (m), speed v (m/s) and effective averaged acceleration (m/s²;
    /// 0 while stopped).
    pub fn motion(&self) -> Kin {
        let m = self.state.motion;
        Kin {
            d: m.x,
            v: m.v,
            a: m.a,
        }
    }

    /// DOF `index` of the vehicle (panics if out of range).
    pub fn dof(&self, index: usize) -> Kin {
        let q = &self.state.dofs;
        Kin {
            d: q.d[index],
            v: q.v[index],
            a: q.a[index],
        }
    }

    /// Wheel `j`'s (front first) vertical contact force (compression positive, N) and
    /// longitudinal force on the road (+X, N); panics if out of range.
    pub fn wheel_force(&self, j: usize) -> (f64, f64) {
        (self.contacts[2 * j].force, self.contacts[2 * j + 1].force)
    }

    /// The value of a channel: a DOF's displacement, or a force.
    pub fn channel(&self, id: ChannelId) -> f64 {
        match self.model.channels[id.0].quantity {
            Quantity::Dof(i) => self.state.dofs.d[i],
            Quantity::WheelVertical(j) => self.wheel_force(j).0,
            Quantity::WheelLongitudinal(j) => self.wheel_force(j).1,
            Quantity::Zero => 0.0,
        }
    }

    /// The kinematic triple of a channel that reads a DOF (zeros for [`Quantity::Zero`]),
    /// `None` for forces.
    pub fn channel_kin(&self, id: ChannelId) -> Option<Kin> {
        match self.model.channels[id.0].quantity {
            Quantity::Dof(i) => Some(self.dof(i)),
            Quantity::Zero => Some(Kin::default()),
            Quantity::WheelVertical(_) | Quantity::WheelLongitudinal(_) => None,
        }
    }
}
