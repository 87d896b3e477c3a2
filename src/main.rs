/// Runs before the Rust runtime, which reopens a closed standard output on /dev/null: records
/// whether `pfc … >&-` closed it, so that the summary is not lost without a word.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static RECORD_STDOUT_STATE: extern "C" fn() = pfc::output::record_stdout_state;

fn main() {
    // SIGINT/SIGTERM/SIGHUP remove this run's staging folders before it dies (first, before
    // any other thread starts, so that every thread blocks them)
    pfc::output::install_signal_cleanup();
    // Die quietly on a closed pipe (`pfc … | head`) instead of panicking in println!.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // A print path that still uses println! and meets a full or closed stdout (`> /dev/full`)
    // exits like every other failed write, with code 2 and a message, not a panic (code 101).
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to std") {
            pfc::output::warn(&format!("error: cannot write to standard output: {message}"));
            std::process::exit(2);
        }
        default_hook(info);
    }));
    std::process::exit(pfc::cli::run());
}
