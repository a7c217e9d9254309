//! The kinematics and trajectory sampling never allocate: a counting global allocator watches
//! the elbow arm's functions and the Cartesian and joint-space reference samples.

use std::hint::black_box;

use detector::kinematics::{Branch, Elbow, ElbowArm, FromDescription, InverseKinematics, Shoulder};
use detector::trajectory::{JointMove, JointPath, JointReference, JointSegment, paper_path};
use dynamics::{Chain, robots};

use symdyn_test_support::allocator::{Counting, allocations};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn kinematics_and_reference_samples_do_not_allocate() {
    let description = robots::builtin("elbow3r").expect("built-in");
    let arm = ElbowArm::from_description(&description).expect("an elbow arm");
    let branch = Branch::new(Shoulder::Front, Elbow::Up);
    let reference = JointReference::new(paper_path(), arm, branch);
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
