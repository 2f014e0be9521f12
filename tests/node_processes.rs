//! `cuebench plant` and `cuebench mpmca` as library calls (`nodes::plant_process`,
//! `nodes::mpmca_process`): what the CLI files call. The full three-process sessions are in
//! `tests/three_processes.rs`; here the ends that need no peer.

use std::net::{SocketAddr, UdpSocket};

use cuebench::nodes::mpmca_process::{run_mpmca_process, MpmcaProcess};
use cuebench::nodes::plant_process::{run_plant_process, PlantProcess};

fn free_loopback_port() -> SocketAddr {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
}

#[test]
fn a_controller_without_a_robot_ends_in_words_naming_its_address() {
    let listen = free_loopback_port();
    let p = MpmcaProcess {
        scenario: "default".into(),
        realtime: false,
        rsi_listen: Some(listen),
        robot_timeout_s: 0.3,
        cms: None,
        reference: free_loopback_port(),
        record: None,
        live: None,
    };
    let mut lines = Vec::new();
    let e = run_mpmca_process(&p, &mut |l| lines.push(l)).unwrap_err();
    let text = format!("{e:#}");
    assert!(
        text.contains(&format!("no <Rob> from a robot at {listen} within 300ms")),
        "{text}"
    );
    // Before waiting it said where it waits.
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].starts_with(&format!("mpmca: waiting for the robot on {listen}")));
}

#[test]
fn a_plant_with_too_many_cycles_or_no_peer_is_refused_before_binding() {
    let base = PlantProcess {
        scenario: "default".into(),
        realtime: false,
        sensor: None,
        bind: None,
        listen: None,
        cycles: None,
        late_limit: 5,
        record: None,
        live: None,
    };
    let e = run_plant_process(&base, &mut |_| {}).unwrap_err();
    assert!(e.to_string().contains("give --sensor HOST:PORT"), "{e}");
    // 86 400 s at 12 ms is 7.2 million cycles: one more is refused, naming the flag.
    let too_many = PlantProcess {
        cycles: Some(7_200_001),
        sensor: Some(free_loopback_port()),
        ..base
    };
    let e = run_plant_process(&too_many, &mut |_| {}).unwrap_err();
    assert!(e.to_string().starts_with("--cycles"), "{e}");
}
