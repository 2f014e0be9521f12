//! `sweep slurm`: the `sbatch` scripts of a planned sweep, one array task per point
//! (`--array=0-(n-1)%limit`; each task runs `cuebench sweep run DIR`, which takes its index from
//! `SLURM_ARRAY_TASK_ID`) and the merge as a job depending on the whole array
//! (`--dependency=afterany:<array id>`, so it also lists the points that failed); and their
//! submission with `sbatch --parsable`.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::sweep_plan::Plan;

/// Resources and limits of the array job; every field has a default.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmSettings {
    /// Array tasks running at once (`%limit`); default 32.
    pub limit: usize,
    /// CPUs per task (a lockstep session keeps about one core busy); default 1.
    pub cpus_per_task: u32,
    /// Memory per task, sbatch syntax (`2G`, `500M`); default `2G`.
    pub mem: String,
    /// Time limit per task, sbatch syntax (`[D-]HH:MM:SS` or minutes); default `01:00:00`.
    pub time: String,
    /// Partition; default: the cluster's default partition.
    pub partition: Option<String>,
    /// The `cuebench` binary the jobs run (an absolute path on the nodes); default: this one.
    pub binary: PathBuf,
}

impl Default for SlurmSettings {
    fn default() -> Self {
        Self {
            limit: 32,
            cpus_per_task: 1,
            mem: "2G".into(),
            time: "01:00:00".into(),
            partition: None,
            binary: std::env::current_exe().unwrap_or_else(|_| PathBuf::from("cuebench")),
        }
    }
}

impl SlurmSettings {
    /// Checks the values that go into `#SBATCH` lines (no spaces, sbatch's syntax).
    pub fn validate(&self) -> Result<(), String> {
        if self.limit == 0 {
            return Err("--limit must be at least 1".into());
        }
        if self.cpus_per_task == 0 {
            return Err("--cpus-per-task must be at least 1".into());
        }
        let mem_ok = {
            let digits = self.mem.trim_end_matches(['K', 'M', 'G', 'T']);
            !digits.is_empty()
                && digits.chars().all(|c| c.is_ascii_digit())
                && self.mem.len() - digits.len() <= 1
        };
        if !mem_ok {
            return Err(format!(
                "--mem `{}`: expected a number with K, M, G or T",
                self.mem
            ));
        }
        if self.time.is_empty()
            || !self
                .time
                .chars()
                .all(|c| c.is_ascii_digit() || c == ':' || c == '-')
        {
            return Err(format!(
                "--time `{}`: expected [D-]HH:MM:SS or minutes",
                self.time
            ));
        }
        if let Some(p) = &self.partition {
            if p.is_empty()
                || !p
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            {
                return Err(format!(
                    "--partition `{p}`: letters, digits, '-', '_', '.' only"
                ));
            }
        }
        Ok(())
    }
}

/// `'text'` for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

/// The array script of `plan` (whose folder must be absolute: the jobs run elsewhere).
pub fn array_script(plan: &Plan, s: &SlurmSettings) -> String {
    let dir = plan.dir.to_string_lossy();
    let mut t = format!(
        "#!/bin/bash\n# Written by `cuebench sweep slurm`: sweep `{name}`, {n} point(s), one per \
         array task.\n#SBATCH --job-name=cuebench-{name}\n#SBATCH --array=0-{last}%{limit}\n\
         #SBATCH --ntasks=1\n#SBATCH --cpus-per-task={cpus}\n#SBATCH --mem={mem}\n\
         #SBATCH --time={time}\n#SBATCH --output={dir}/slurm/run-%A_%a.out\n#SBATCH --chdir={dir}\n",
        name = plan.manifest.name,
        n = plan.len(),
        last = plan.len().saturating_sub(1),
        limit = s.limit,
        cpus = s.cpus_per_task,
        mem = s.mem,
        time = s.time,
    );
    if let Some(p) = &s.partition {
        t += &format!("#SBATCH --partition={p}\n");
    }
    t += &format!(
        "set -eu\n# The point index comes from SLURM_ARRAY_TASK_ID; a complete point is skipped.\n\
         exec {} sweep run {}\n",
        quote(&s.binary.to_string_lossy()),
        quote(&dir)
    );
    t
}

/// The merge script (submitted depending on the array job).
pub fn merge_script(plan: &Plan, s: &SlurmSettings) -> String {
    let dir = plan.dir.to_string_lossy();
    let mut t = format!(
        "#!/bin/bash\n# Written by `cuebench sweep slurm`: merges sweep `{name}` once its array \
         job has ended.\n#SBATCH --job-name=cuebench-{name}-merge\n#SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n#SBATCH --mem=1G\n#SBATCH --time=00:30:00\n\
         #SBATCH --output={dir}/slurm/merge-%j.out\n#SBATCH --chdir={dir}\n",
        name = plan.manifest.name,
    );
    if let Some(p) = &s.partition {
        t += &format!("#SBATCH --partition={p}\n");
    }
    t += &format!(
        "set -eu\nexec {} sweep merge {}\n",
        quote(&s.binary.to_string_lossy()),
        quote(&dir)
    );
    t
}

/// Writes `DIR/slurm/run.sbatch` and `DIR/slurm/merge.sbatch`; returns their paths.
pub fn write_scripts(plan: &Plan, s: &SlurmSettings) -> anyhow::Result<(PathBuf, PathBuf)> {
    s.validate().map_err(|e| anyhow::anyhow!(e))?;
    if !plan.dir.is_absolute() {
        anyhow::bail!(
            "{}: the sweep folder must be an absolute path in job scripts",
            plan.dir.display()
        );
    }
    let dir = plan.dir.join("slurm");
    std::fs::create_dir_all(&dir)
        .map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
    let run = dir.join("run.sbatch");
    let merge = dir.join("merge.sbatch");
    for (path, text) in [
        (&run, array_script(plan, s)),
        (&merge, merge_script(plan, s)),
    ] {
        std::fs::write(path, text)
            .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
    }
    Ok((run, merge))
}

/// The point index of this array task: `value` is `$SLURM_ARRAY_TASK_ID` (`None` when unset,
/// i.e. not an array task).
pub fn array_task_index(value: Option<&str>) -> anyhow::Result<usize> {
    let v = value.ok_or_else(|| {
        anyhow::anyhow!(
            "give --index I or --all (SLURM_ARRAY_TASK_ID is not set: not an array task)"
        )
    })?;
    v.trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("SLURM_ARRAY_TASK_ID `{v}` is not a point index"))
}

/// The job id from `sbatch --parsable` output (`123` or `123;cluster`).
pub fn parse_job_id(stdout: &str) -> anyhow::Result<String> {
    let line = stdout
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let id = line.split(';').next().unwrap_or("");
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        anyhow::bail!(
            "sbatch --parsable printed `{}`, not a job id",
            stdout.trim()
        );
    }
    Ok(id.to_string())
}

/// Runs `sbatch --parsable [args] script` and returns the job id.
fn sbatch(args: &[String], script: &Path) -> anyhow::Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| anyhow::anyhow!("running sbatch: {e} (is Slurm installed on this host?)"))?;
    if !out.status.success() {
        anyhow::bail!(
            "sbatch {} failed ({}): {}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    parse_job_id(&String::from_utf8_lossy(&out.stdout))
}

/// Submits the array job, then the merge depending on it; returns (array id, merge id) and
/// records them in `DIR/slurm/jobs.toml`.
pub fn submit(plan: &Plan, run: &Path, merge: &Path) -> anyhow::Result<(String, String)> {
    let array = sbatch(&[], run)?;
    let merge_id = sbatch(&[format!("--dependency=afterany:{array}")], merge)
        .map_err(|e| e.context(format!("the array job {array} was submitted")))?;
    let jobs = plan.dir.join("slurm").join("jobs.toml");
    std::fs::write(
        &jobs,
        format!("array = \"{array}\"\nmerge = \"{merge_id}\"\n"),
    )
    .map_err(|e| anyhow::anyhow!("writing {}: {e}", jobs.display()))?;
    Ok((array, merge_id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn job_ids_parse_with_and_without_a_cluster_name() {
        assert_eq!(parse_job_id("123\n").unwrap(), "123");
        assert_eq!(parse_job_id("4567;main\n").unwrap(), "4567");
        assert!(parse_job_id("sbatch: error").is_err());
        assert!(parse_job_id("").is_err());
    }

    #[test]
    fn array_task_ids_parse_and_a_missing_one_says_what_to_give() {
        assert_eq!(array_task_index(Some(" 7\n")).unwrap(), 7);
        let e = array_task_index(Some("x")).unwrap_err().to_string();
        assert_eq!(e, "SLURM_ARRAY_TASK_ID `x` is not a point index");
        let e = array_task_index(None).unwrap_err().to_string();
        assert!(e.starts_with("give --index I or --all"), "{e}");
    }

    #[test]
    fn quoting_survives_a_quote() {
        assert_eq!(quote("a'b"), "'a'\\''b'");
    }

    #[test]
    fn bad_resources_are_refused_by_name() {
        let mut s = SlurmSettings::default();
        assert!(s.validate().is_ok());
        s.mem = "2 G".into();
        assert!(s.validate().unwrap_err().contains("--mem"));
        s.mem = "2G".into();
        s.time = "1h".into();
        assert!(s.validate().unwrap_err().contains("--time"));
    }
}
