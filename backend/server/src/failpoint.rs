//! Fault injection for the crash tests: with `TASKSTUDIO_FAILPOINT=<name>` set,
//! reaching the named point prints `failpoint <name> reached` to stderr and
//! stalls forever, so a test can `kill -9` the process at exactly that moment.
//! Unset (always, outside tests) it costs one environment lookup.

pub async fn hit(name: &str) {
    if std::env::var("TASKSTUDIO_FAILPOINT").is_ok_and(|v| v == name) {
        eprintln!("failpoint {name} reached");
        std::future::pending::<()>().await;
    }
}
