//! Nothing on the lab's per-sample path allocates, watched by the counting global allocator of
//! this test binary (`main.rs`): the elbow arm's kinematics and the Cartesian and joint-space
//! reference samples; one plant interval (RK4 with forces acting) on the elbow arm with its
//! closed-form end effector and on the 7-joint arm with forces at points of two links; and a
//! replay, whose allocations do not grow with the log's length. The detector cycle's own test
//! is the core's (`detector-core/tests/it/no_allocation.rs`).

use std::hint::black_box;

use detector::kinematics::{
    ArmKinematics, Branch, ContactPoint, Elbow, ElbowArm, FromDescription, InverseKinematics,
    Shoulder, TipInverse,
};
use detector::simulation::{
    AppliedForce, ContactModel, Contacts, ForceSchedule, ForceShape, Plant, Side, State,
};
use detector::trajectory::{JointMove, JointPath, JointReference, JointSegment, paper_path};
use dynamics::{Chain, robots};

use symdyn_test_support::allocator::allocations;

#[test]
fn kinematics_and_reference_samples_do_not_allocate() {
    let description = robots::builtin("elbow3r").expect("built-in");
    let arm = ElbowArm::from_description(&description).expect("an elbow arm");
    let branch = Branch::new(Shoulder::Front, Elbow::Up);
    let reference = JointReference::new(paper_path(), TipInverse::from(arm), branch);
    let chain = Chain::<3>::from_description(&description).expect("three joints");
    let (body, frame) = dynamics::chain::frame_of(&description, "link3").expect("a frame");
    let (q, qd, p) = ([0.3, 0.9, -1.4], [0.5, -0.5, 1.0], [0.4, 0.2, 0.7]);
    let segment = |motion| JointSegment {
        motion,
        phase: None,
    };
    let joint_path = JointPath::new(
        &[0.0; 7],
        &[
            segment(JointMove::Joint {
                to: vec![0.5; 7],
                duration: 2.0,
            }),
            segment(JointMove::Rest { duration: 1.0 }),
            segment(JointMove::Via {
                points: vec![vec![0.2; 7], vec![-0.4; 7], vec![0.0; 7]],
                durations: vec![1.0, 2.0, 1.5],
            }),
        ],
    )
    .expect("a valid joint-space path");
    // The counter sees allocations at all (so a zero below means something).
    assert!(allocations(|| drop(black_box(vec![1.0_f64; 3]))) > 0);
    let count = allocations(|| {
        black_box(arm.forward(black_box(&q)));
        black_box(arm.jacobian(&q));
        black_box(arm.jacobian_derivative(&q, &qd));
        black_box(arm.inverse_condition(&q));
        black_box(arm.solve_jacobian(&q, &qd, 1e-3)).expect("regular");
        black_box(arm.inverse(&p, branch)).expect("reachable");
        black_box(arm.inverse_all(&p)).expect("reachable");
        black_box(arm.branch(&q)).expect("regular");
        black_box(arm.inverse_motion(&p, &qd, &qd, branch, 1e-3)).expect("regular");
        black_box(chain.frame_pose(&q, body, &frame)).expect("a body");
        black_box(chain.point_jacobian(&q, body, [0.1, 0.0, 0.0])).expect("a body");
        for i in 0..1400 {
            let t = black_box(i as f64 * 0.01 - 0.5);
            black_box(reference.path().sample(t));
            black_box(reference.path().phase_at(t));
            black_box(reference.sample(t)).expect("on the paper's path");
            black_box(joint_path.sample::<7>(t)).expect("seven joints");
        }
    });
    assert_eq!(count, 0);
}

fn push(start: f64, force: [f64; 3]) -> AppliedForce {
    AppliedForce {
        name: "push".into(),
        shape: ForceShape::Pulse,
        start,
        end: 1.0,
        force: Some(force),
        rate: None,
        link: None,
        point: None,
    }
}

#[test]
fn a_plant_interval_does_not_allocate() {
    assert!(allocations(|| drop(std::hint::black_box(vec![1.0_f64; 3]))) > 0);
    let description = dynamics::robots::builtin("elbow3r").unwrap();
    let tip = ArmKinematics::<3>::new(&description)
        .unwrap()
        .point(3, [0.4, 0.0, 0.0])
        .unwrap();
    assert!(tip.is_closed_form());
    let forces = ForceSchedule::new(vec![push(0.0, [0.0, -20.0, -15.0])]).unwrap();
    let mut plant = Plant::new(
        dynamics::Elbow3R,
        tip,
        State {
            q: [0.4, 0.3, -0.6],
            qd: [0.5, -0.5, 1.0],
        },
    );
    let count = allocations(|| {
        for k in 0..100 {
            let t = f64::from(k) * 1e-3;
            plant
                .advance(&forces, &[0.0, 60.0, 10.0], t, t + 1e-3, 2)
                .unwrap();
        }
    });
    assert_eq!(count, 0, "plant");
}

#[test]
fn a_seven_joint_plant_with_forces_on_two_links_does_not_allocate() {
    let description = dynamics::robots::builtin("panda7").unwrap();
    let kinematics = ArmKinematics::<7>::new(&description).unwrap();
    let point = |body, p| kinematics.point(body, p).unwrap();
    let contacts = Contacts::new(
        point(7, [0.0; 3]),
        vec![point(5, [0.0, 0.05, -0.1]), point(7, [0.0; 3])],
    );
    let forces = ForceSchedule::new(vec![
        push(0.0, [20.0, 0.0, -10.0]),
        push(0.05, [0.0, 30.0, 0.0]),
    ])
    .unwrap();
    let q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
    let mut plant = Plant::new(
        dynamics::generated::Panda7,
        contacts.clone(),
        State { q, qd: [0.1; 7] },
    );
    let count = allocations(|| {
        for k in 0..100 {
            let t = f64::from(k) * 1e-3;
            plant.advance(&forces, &[0.0; 7], t, t + 1e-3, 2).unwrap();
            let tau = contacts.external_torque(&q, &forces, t, Side::After);
            let acting = contacts.acting_at(&forces, t, Side::After);
            std::hint::black_box(acting.force_estimate(&q, &tau));
            std::hint::black_box(contacts.tip().position(&q));
        }
    });
    assert_eq!(count, 0, "7-joint plant");
}

/// A 1 kHz log of the elbow arm held still against gravity (τ = g(q)), `rows` rows long,
/// formatted row by row into a fixed buffer as it is read: never stored whole.
struct StillLog {
    rows: u64,
    next: u64,
    tau: [f64; 3],
    line: [u8; 256],
    len: usize,
    at: usize,
}

const STILL_Q: [f64; 3] = [0.3, 0.4, -0.8];

impl StillLog {
    fn new(rows: u64) -> Self {
        use dynamics::DynamicsModel;
        let header = b"t,q1,q2,q3,tau1,tau2,tau3\n";
        let mut line = [0; 256];
        line[..header.len()].copy_from_slice(header);
        StillLog {
            rows,
            next: 0,
            tau: dynamics::Elbow3R.gravity(&STILL_Q),
            line,
            len: header.len(),
            at: 0,
        }
    }
}

impl std::io::Read for StillLog {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        if self.at == self.len {
            if self.next == self.rows {
                return Ok(0);
            }
            let capacity = self.line.len();
            let mut cursor = &mut self.line[..];
            let ([q1, q2, q3], [t1, t2, t3]) = (STILL_Q, self.tau);
            let t = self.next as f64 / 1000.0;
            std::io::Write::write_fmt(
                &mut cursor,
                format_args!("{t},{q1},{q2},{q3},{t1},{t2},{t3}\n"),
            )?;
            self.len = capacity - cursor.len();
            self.at = 0;
            self.next += 1;
        }
        let n = buffer.len().min(self.len - self.at);
        buffer[..n].copy_from_slice(&self.line[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

/// The allocations of replaying a still log of `rows` rows on the elbow arm's generated model
/// (time series to a sink), and the replay's sample count.
fn replay_allocations(rows: u64) -> (usize, u64) {
    use detector::choice::EstimatorKind;
    use detector::replay::{MonitorSettings, ThresholdFile, Thresholds, TorqueSide};
    let file = ThresholdFile {
        settings: MonitorSettings {
            estimator: EstimatorKind::Observer,
            k0: 100.0,
            k_sigma: 50.0,
            k_r: vec![50.0; 3],
            arming_delay: 0.25,
            torque: TorqueSide::Motor,
        },
        thresholds: Thresholds {
            sigma: 1.0,
            r: vec![1.0; 3],
        },
        calibration: None,
    };
    let mut samples = 0;
    let allocated = allocations(|| {
        let mut log =
            detector::log::LogReader::<_, 3>::new(StillLog::new(rows), "still.csv").expect("a log");
        let replayed =
            detector::replay::replay(dynamics::Elbow3R, &mut log, &file, &mut std::io::sink())
                .expect("replays");
        assert!(replayed.detections.is_empty(), "{:?}", replayed.detections);
        samples = replayed.samples;
    });
    (allocated, samples)
}

/// A replay of 10⁶ rows makes the allocations of one of 10⁴ (its buffers, the decimated plots'
/// fixed buckets, the reading thread and its channels), none per row: its memory does not grow
/// with the log. Counted on this thread, after a first replay (a thread's first wait on a
/// channel allocates what it keeps for the next); the reading thread's work is the log
/// reader's, whose rows allocate nothing (`log_format::a_million_rows_are_read_in_constant_memory`).
#[test]
fn a_replay_of_a_million_rows_allocates_what_one_of_ten_thousand_does() {
    replay_allocations(1_000);
    let (short, short_samples) = replay_allocations(10_000);
    let (long, long_samples) = replay_allocations(1_000_000);
    assert_eq!((short_samples, long_samples), (10_000, 1_000_000));
    assert!(short > 0, "the counter sees the replay's buffers");
    assert_eq!(
        long, short,
        "allocations of a 10⁶-row replay against a 10⁴-row one"
    );
}
