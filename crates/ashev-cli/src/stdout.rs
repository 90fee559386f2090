//! Standard output that ends quietly when its reader goes away (`ashev list | head -1`): a write to a
//! closed pipe exits with code 0 and no message, as a command whose output was simply not wanted; any
//! other write error is reported on stderr (exit 1).

use std::io::Write;

/// Print one line (the [`say!`] macro is `println!` through this).
pub fn line(args: std::fmt::Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(1);
    }
}

/// `println!` that ends the program quietly on a closed pipe ([`line()`]).
macro_rules! say {
    ($($t:tt)*) => {
        $crate::stdout::line(format_args!($($t)*))
    };
}
pub(crate) use say;
