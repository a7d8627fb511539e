//! `spectral`: the stationary statistics of the linear half vehicle on an ISO 8608 random road, with
//! no simulation (`cargo xtask spectral`; `spectral --help` tells the options).

use std::process::ExitCode;

use fmu_driver::cli::{main as run_tool, print};
use spectral::{cli, statistics, Weightings};

fn main() -> ExitCode {
    run_tool("spectral", |args| {
        let Some(options) = cli::parse(args)? else { return Ok(()) };
        let stats = statistics(&options.parameters, &options.road, options.y_seat, &Weightings::iso2631())
            .map_err(|e| e.to_string())?;
        print(&cli::report(&options, &stats));
        Ok(())
    })
}
