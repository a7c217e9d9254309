//! The one place where a robot known only at run time meets the lab, generic over its joint
//! count N and its nominal model: a generated model through
//! `dynamics::generated::visit_generated` (which hands over the model with its N), a
//! description's Newton–Euler model by matching its joint count (1 to
//! [`MAX_JOINTS`](crate::robot::MAX_JOINTS)). A task ([`ArmTask`]) then runs with a
//! [`Setup`] of that arm.

use super::{Setup, SetupError, setup::NominalModel};
use crate::choice::ModelChoice;
use crate::robot::{MAX_JOINTS, Robot};
use dynamics::generated::{ModelVisitor, visit_generated};
use dynamics::{DynamicsModel, NewtonEuler};

/// Something to do with the setup of an arm whose joint count and model are known only at run
/// time: [`dispatch`] builds the setup and calls [`ArmTask::run`] with it.
pub trait ArmTask {
    /// What the task returns.
    type Output;
    /// Runs the task on `setup`.
    fn run<M: NominalModel<N> + 'static, const N: usize>(self, setup: Setup<M, N>) -> Self::Output;
}

/// Which arm a task runs on, and how its setup is built.
#[derive(Debug, Clone, Copy)]
pub struct ArmRequest<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// The nominal model; `None`: the generated one when the robot has a built-in generated
    /// model, else Newton–Euler.
    pub model: Option<ModelChoice>,
    /// Random configurations for the observer bounds of an arm of more than 3 joints (`None`:
    /// the default).
    pub bound_samples: Option<usize>,
    /// The most samples a run may have.
    pub max_samples: usize,
}

impl ArmRequest<'_> {
    /// The model a request with `model` = `None` gets.
    pub fn model_choice(&self) -> ModelChoice {
        self.model.unwrap_or(if self.robot.generated().is_some() {
            ModelChoice::Generated
        } else {
            ModelChoice::NewtonEuler
        })
    }
}

/// Builds the setup that `request` describes and runs `task` on it.
pub fn dispatch<T: ArmTask>(request: ArmRequest<'_>, task: T) -> Result<T::Output, SetupError> {
    let robot = request.robot;
    match request.model_choice() {
        ModelChoice::Generated => {
            let name = robot.generated().ok_or_else(|| {
                SetupError(format!(
                    "--model generated: robot `{}` (`robot` = {:?}) has no built-in generated model (built in: {}; a description file is computed by one only when it is exactly a built-in description): use --model newton-euler",
                    robot.name(),
                    robot.spec(),
                    dynamics::generated::GENERATED_MODELS.join(", ")
                ))
            })?;
            visit_generated(name, Generated { request, task }).ok_or_else(|| {
                SetupError(format!("robot `{name}`: no generated model of that name"))
            })?
        }
        ModelChoice::NewtonEuler => match robot.joints() {
            1 => newton_euler::<T, 1>(request, task),
            2 => newton_euler::<T, 2>(request, task),
            3 => newton_euler::<T, 3>(request, task),
            4 => newton_euler::<T, 4>(request, task),
            5 => newton_euler::<T, 5>(request, task),
            6 => newton_euler::<T, 6>(request, task),
            7 => newton_euler::<T, 7>(request, task),
            joints => Err(SetupError(format!(
                "robot `{}` has {joints} joints; the lab runs arms of 1 to {MAX_JOINTS} joints",
                robot.name()
            ))),
        },
    }
}

/// The Newton–Euler setup of an N-joint robot, and the task on it.
fn newton_euler<T: ArmTask, const N: usize>(
    request: ArmRequest<'_>,
    task: T,
) -> Result<T::Output, SetupError> {
    let robot = request.robot;
    let model = NewtonEuler::<N>::new(robot.description())
        .map_err(|error| SetupError(format!("robot `{}`: {error}", robot.name())))?;
    run_on(request, ModelChoice::NewtonEuler, model, task)
}

/// Builds the setup with `model` and runs `task` on it.
fn run_on<T: ArmTask, M: NominalModel<N> + 'static, const N: usize>(
    request: ArmRequest<'_>,
    choice: ModelChoice,
    model: M,
    task: T,
) -> Result<T::Output, SetupError> {
    let setup = Setup::new(request.robot, choice, model, request.bound_samples)?
        .with_max_samples(request.max_samples);
    Ok(task.run(setup))
}

/// The visitor that receives a generated model with its N.
struct Generated<'a, T> {
    request: ArmRequest<'a>,
    task: T,
}

impl<T: ArmTask> ModelVisitor for Generated<'_, T> {
    type Output = Result<T::Output, SetupError>;

    fn visit<const N: usize, M: DynamicsModel<N> + Copy + Send + Sync + 'static>(
        self,
        model: M,
    ) -> Self::Output {
        run_on(self.request, ModelChoice::Generated, model, self.task)
    }
}
