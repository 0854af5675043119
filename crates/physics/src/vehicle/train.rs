//! Trains (traffic contract): a row of cars of any kinds, moving as one. The couplers keep
//! the spacing, so the train has one averaged motion and one a0; each car keeps its own
//! suspension DOFs and its inertia `−m·a0`, and the cars interact only through the road.
//!
//! The assembled train is the cars' models side by side (block-diagonal matrices), each car's
//! wheels shifted back by the car's offset. Names: every DOF and channel of car i is
//! `car[i].<name>` (i from 1); the train's own `body.w` and `body.pitch` read the first car's
//! body; `axle[j].R`, `axle[j].Rx` number the axles over the whole train, front first.
use nalgebra::DMatrix;

use super::builder::{axle_channels, Channel, PointNode, Quantity, VehicleModel, WheelContact};
use super::VehicleKind;
use crate::error::check::out_of_range;
use crate::error::{Param, PhysicsError};

/// The kind's name.
pub const NAME: &str = "train";

/// Most cars of one train: high-speed trains have up to 20 cars (two coupled sets), a train of
/// rail cars is dense in its DOFs (17 per car) at assembly: 50 cars assemble in 0.5 s, 100 took
/// 10 s (`--profile ci`, docs/vehicles.md). Longer trains: moving forces.
pub const MAX_CARS: usize = 50;

/// One car of a train.
#[derive(Debug, Clone, PartialEq)]
pub struct Car {
    /// The car's kind and parameters (not itself a train).
    pub kind: VehicleKind,
    /// Distance of the car's first axle behind the train's first axle (m).
    pub offset: f64,
}

/// A row of cars moving as one.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainParams {
    /// The cars, front first; the first has offset 0.
    pub cars: Vec<Car>,
}

impl TrainParams {
    /// Cars one behind the other: car i + 1's first axle is `gaps[i]` behind car i's last
    /// axle (the coupling distance between the two facing axles, m).
    pub fn coupled(cars: Vec<VehicleKind>, gaps: &[f64]) -> Self {
        let mut offset = 0.0;
        let mut row = Vec::with_capacity(cars.len());
        for (i, kind) in cars.into_iter().enumerate() {
            let length = kind.length();
            row.push(Car { kind, offset });
            offset += length + gaps.get(i).copied().unwrap_or(0.0);
        }
        TrainParams { cars: row }
    }

    /// 1 ..= [`MAX_CARS`] cars, none a train; each car valid; the first at offset 0 and
    /// each next no further forward than the one before.
    pub fn validate(&self, index: usize) -> Result<(), PhysicsError> {
        let n = self.cars.len();
        if !(1..=MAX_CARS).contains(&n) {
            return Err(out_of_range(
                Param::Vehicle {
                    index,
                    field: "cars",
                },
                n as f64,
                ">= 1 and <= 50",
            ));
        }
        let mut previous = 0.0;
        for (i, car) in self.cars.iter().enumerate() {
            let param = Param::Car {
                index,
                car: i,
                field: "offset",
            };
            if matches!(car.kind, VehicleKind::Train(_)) {
                return Err(out_of_range(param, 0.0, "a car, not a train"));
            }
            if (i == 0 && car.offset != 0.0)
                || !(car.offset.is_finite() && car.offset >= previous && car.offset <= 1e4)
            {
                return Err(out_of_range(
                    param,
                    car.offset,
                    "0 for the first car, then >= the previous car's offset and <= 1e4 m",
                ));
            }
            previous = car.offset;
            car.kind.validate(index)?;
        }
        Ok(())
    }

    /// The cars' models side by side.
    pub fn assemble(&self) -> VehicleModel {
        let cars: Vec<(VehicleModel, f64)> = self
            .cars
            .iter()
            .map(|c| (c.kind.assemble(), c.offset))
            .collect();
        concatenate(&cars)
    }
}

/// The models of `cars` (each with its offset behind the first axle) as one vehicle.
fn concatenate(cars: &[(VehicleModel, f64)]) -> VehicleModel {
    let n: usize = cars.iter().map(|(m, _)| m.n_dofs()).sum();
    let (mut mass, mut damping, mut stiffness) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let (mut longitudinal, mut vertical) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut braking_mass = Vec::with_capacity(n);
    let (mut wheels, mut dof_names, mut channels) = (Vec::new(), Vec::new(), Vec::new());
    let mut first_body = Vec::new();
    let mut start = 0;
    for (i, (car, offset)) in cars.iter().enumerate() {
        let m = car.n_dofs();
        for (target, source) in [
            (&mut mass, &car.mass),
            (&mut damping, &car.damping),
            (&mut stiffness, &car.stiffness),
        ] {
            target.view_mut((start, start), (m, m)).copy_from(source);
        }
        longitudinal.extend_from_slice(&car.longitudinal);
        braking_mass.extend_from_slice(&car.braking_mass);
        vertical.extend_from_slice(&car.vertical);
        let prefix = format!("car[{}].", i + 1);
        dof_names.extend(car.dof_names.iter().map(|d| format!("{prefix}{d}")));
        let first_wheel = wheels.len();
        for w in &car.wheels {
            wheels.push(WheelContact {
                offset: offset + w.offset,
                node: PointNode {
                    dofs: [w.node.dofs[0] + start, w.node.dofs[1] + start],
                },
                ..*w
            });
        }
        for c in &car.channels {
            let quantity = match c.quantity {
                Quantity::Dof(d) => Quantity::Dof(d + start),
                Quantity::WheelVertical(j) => Quantity::WheelVertical(j + first_wheel),
                Quantity::WheelLongitudinal(j) => Quantity::WheelLongitudinal(j + first_wheel),
                Quantity::Zero => Quantity::Zero,
            };
            if i == 0 && (c.name == "body.w" || c.name == "body.pitch") {
                first_body.push(Channel {
                    name: c.name.clone(),
                    quantity,
                });
            }
            channels.push(Channel {
                name: format!("{prefix}{}", c.name),
                quantity,
            });
        }
        start += m;
    }
    channels.append(&mut first_body);
    channels.extend(axle_channels(wheels.len()));
    VehicleModel {
        kind: NAME,
        mass,
        damping,
        stiffness,
        wheels,
        longitudinal,
        vertical,
        braking_mass,
        dof_names,
        channels,
    }
}
