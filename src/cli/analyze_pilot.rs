//! `cuebench analyze pilot` (not built yet).

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`analyze pilot` is not built yet")
}
