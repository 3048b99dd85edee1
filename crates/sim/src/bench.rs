//! The parallel benchmark runner: scenarios × planners × runs on a rayon
//! pool, results in a fixed order whatever the thread count (SPEC §11).
//!
//! The runner knows nothing about missions: it takes a list of [`Job`]s and
//! a function that turns one job into a [`RunMetrics`] record. Run `i` of
//! every planner uses the same seed, [`run_seed`]`(base, i)`.
//!
//! ```
//! use indoorsim_sim::{BenchOptions, RunMetrics, RunStatus, make_jobs, run_jobs};
//! let jobs = make_jobs(&["B"], &["rrt", "rrt-star"], 3, 42);
//! assert_eq!(jobs.len(), 6);
//! let out = run_jobs(&jobs, &BenchOptions::new(2), |job| {
//!     let mut m = RunMetrics::new(&job.scenario, &job.planner, job.run_index, job.seed);
//!     m.status = RunStatus::Reached;
//!     m.plans = 1 + job.seed % 3;
//!     Ok(m)
//! })
//! .unwrap();
//! assert!(!out.cancelled);
//! assert_eq!(out.runs.len(), 6);
//! assert_eq!(out.summaries.len(), 2);
//! assert_eq!(out.runs[3].planner, "rrt-star");
//! ```

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::SimError;
use crate::metrics::RunMetrics;
use crate::seed::run_seed;
use crate::summary::{BenchSummary, SummaryBuilder};

/// One benchmark run to perform: which scenario, which planner, which run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    /// Position of the job in the job list (0-based).
    pub index: usize,
    /// Index of the scenario in the caller's scenario list.
    pub scenario_index: usize,
    /// Scenario name (goes into the record).
    pub scenario: String,
    /// Index of the planner in the caller's planner list.
    pub planner_index: usize,
    /// Planner name (goes into the record).
    pub planner: String,
    /// Run number within (scenario, planner), 0-based.
    pub run_index: u64,
    /// The run's seed, `run_seed(base, run_index)`: the same for every
    /// planner and scenario at this run index.
    pub seed: u64,
}

/// The jobs of a benchmark, scenario-major, then planner, then run index:
/// for each scenario, for each planner, runs `0 … runs − 1` with seed
/// [`run_seed`]`(base_seed, run_index)`.
///
/// ```
/// use indoorsim_sim::{make_jobs, run_seed};
/// let jobs = make_jobs(&["A", "B"], &["rrt"], 2, 7);
/// let order: Vec<(&str, u64)> = jobs.iter().map(|j| (j.scenario.as_str(), j.run_index)).collect();
/// assert_eq!(order, [("A", 0), ("A", 1), ("B", 0), ("B", 1)]);
/// assert_eq!(jobs[3].seed, run_seed(7, 1));
/// ```
pub fn make_jobs<S: AsRef<str>, P: AsRef<str>>(scenarios: &[S], planners: &[P], runs: u64, base_seed: u64) -> Vec<Job> {
    let list = JobList::new(scenarios, planners, RunIndices::all(runs), base_seed);
    (0..list.len()).map(|i| list.job(i)).collect()
}

/// Which run indices of each (scenario, planner) a benchmark runs: `count`
/// of them, `first`, `first + step`, … (all runs: first 0, step 1; shard
/// K/N: first K, step N).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunIndices {
    /// The first run index.
    pub first: u64,
    /// The distance between consecutive run indices (at least 1).
    pub step: u64,
    /// How many run indices.
    pub count: u64,
}

impl RunIndices {
    /// Run indices `0 … runs − 1`.
    pub fn all(runs: u64) -> Self {
        Self { first: 0, step: 1, count: runs }
    }

    /// The run indices `i < runs` with `i % count == index` (a shard).
    pub fn shard(runs: u64, index: u64, count: u64) -> Self {
        let count = count.max(1);
        let n = if index < runs { (runs - index).div_ceil(count) } else { 0 };
        Self { first: index, step: count, count: n }
    }
}

/// Something that lists jobs by position, so a benchmark of 10⁸ runs never
/// holds its job list: a slice of [`Job`]s or a [`JobList`].
pub trait JobSource: Sync {
    /// How many jobs.
    fn len(&self) -> usize;
    /// Whether there are no jobs.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Job `index` (`index < len()`), its [`Job::index`] set to `index`.
    fn job(&self, index: usize) -> Job;
}

impl JobSource for [Job] {
    fn len(&self) -> usize {
        <[Job]>::len(self)
    }

    fn job(&self, index: usize) -> Job {
        Job { index, ..self[index].clone() }
    }
}

/// The jobs of a benchmark computed from their position, in
/// [`make_jobs`]' order (scenario-major, then planner, then run).
///
/// ```
/// use indoorsim_sim::{JobList, JobSource, RunIndices, make_jobs};
/// let list = JobList::new(&["A", "B"], &["rrt", "rrt-star"], RunIndices::all(3), 5);
/// let all = make_jobs(&["A", "B"], &["rrt", "rrt-star"], 3, 5);
/// assert_eq!((0..list.len()).map(|i| list.job(i)).collect::<Vec<_>>(), all);
/// let shard = JobList::new(&["A"], &["rrt"], RunIndices::shard(5, 1, 2), 5);
/// assert_eq!((0..shard.len()).map(|i| shard.job(i).run_index).collect::<Vec<_>>(), [1, 3]);
/// ```
#[derive(Debug, Clone)]
pub struct JobList {
    scenarios: Vec<String>,
    planners: Vec<String>,
    runs: RunIndices,
    base_seed: u64,
}

impl JobList {
    /// The jobs of `scenarios` × `planners` × the run indices `runs`.
    pub fn new<S: AsRef<str>, P: AsRef<str>>(
        scenarios: &[S],
        planners: &[P],
        runs: RunIndices,
        base_seed: u64,
    ) -> Self {
        Self {
            scenarios: scenarios.iter().map(|s| s.as_ref().to_string()).collect(),
            planners: planners.iter().map(|p| p.as_ref().to_string()).collect(),
            runs: RunIndices { step: runs.step.max(1), ..runs },
            base_seed,
        }
    }
}

impl JobSource for JobList {
    fn len(&self) -> usize {
        let groups = (self.scenarios.len() * self.planners.len()) as u64;
        usize::try_from(groups.saturating_mul(self.runs.count)).unwrap_or(usize::MAX)
    }

    fn job(&self, index: usize) -> Job {
        let per_group = self.runs.count as usize;
        let (group, nth) = (index / per_group, index % per_group);
        let (scenario_index, planner_index) = (group / self.planners.len(), group % self.planners.len());
        let run_index = self.runs.first + nth as u64 * self.runs.step;
        Job {
            index,
            scenario_index,
            scenario: self.scenarios[scenario_index].clone(),
            planner_index,
            planner: self.planners[planner_index].clone(),
            run_index,
            seed: run_seed(self.base_seed, run_index),
        }
    }
}

/// Progress of a benchmark, reported after each finished job.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Jobs finished so far (including this one).
    pub done: usize,
    /// Jobs in the benchmark.
    pub total: usize,
    /// Index of the job that just finished.
    pub job_index: usize,
}

/// The most worker threads a benchmark may ask for: more than any machine
/// this runs on has cores, few enough that asking never exhausts memory
/// (a mistyped `--threads 100000000` would spawn them all).
pub const MAX_THREADS: usize = 1024;

/// A progress callback; called from worker threads, so it must be `Sync`.
pub type ProgressFn<'a> = dyn Fn(Progress) + Sync + 'a;

/// How to run a benchmark.
#[derive(Clone, Copy)]
pub struct BenchOptions<'a> {
    /// Worker threads; 0 = one per core (rayon's default).
    pub threads: usize,
    /// Called after every finished job.
    pub progress: Option<&'a ProgressFn<'a>>,
    /// When set to `true` (e.g. by a Ctrl-C handler), jobs not yet started
    /// are skipped; checked before each job.
    pub cancel: Option<&'a AtomicBool>,
}

impl std::fmt::Debug for BenchOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BenchOptions")
            .field("threads", &self.threads)
            .field("progress", &self.progress.map(|_| "<callback>"))
            .field("cancel", &self.cancel)
            .finish()
    }
}

impl<'a> BenchOptions<'a> {
    /// `threads` workers (0 = one per core), no progress callback, no cancellation.
    pub fn new(threads: usize) -> Self {
        Self { threads, progress: None, cancel: None }
    }

    /// With a progress callback.
    pub fn with_progress(mut self, progress: &'a ProgressFn<'a>) -> Self {
        self.progress = Some(progress);
        self
    }

    /// With a cancellation flag.
    pub fn with_cancel(mut self, cancel: &'a AtomicBool) -> Self {
        self.cancel = Some(cancel);
        self
    }
}

/// What a benchmark produced.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOutput {
    /// The records in job order: all of them, or a prefix when cancelled.
    pub runs: Vec<RunMetrics>,
    /// Indices of the jobs without a record because of cancellation (not
    /// started, or finished after the first job that was not), ascending.
    pub skipped: Vec<usize>,
    /// Whether the cancellation flag stopped the benchmark before every job ran.
    pub cancelled: bool,
    /// One summary per (scenario, planner) over the finished runs, in job order.
    pub summaries: Vec<BenchSummary>,
    /// Worker threads the pool ran (after `RAYON_NUM_THREADS` and the core
    /// count when `threads` was 0).
    pub threads: usize,
}

/// Runs every job with `run` on a pool of `options.threads` threads and
/// returns the records in job order, so the output is identical for any
/// thread count as long as `run` is a deterministic function of its job.
///
/// The first job that fails stops the benchmark: jobs not yet started are
/// skipped and the error of the earliest failed job is returned. Fails too
/// if the thread pool cannot be built. A panic inside `run` propagates to
/// the caller.
pub fn run_jobs<F>(jobs: &[Job], options: &BenchOptions<'_>, run: F) -> Result<BenchOutput, SimError>
where
    F: Fn(&Job) -> Result<RunMetrics, SimError> + Sync,
{
    let pool = JobPool::new(options.threads)?;
    let mut runs = Vec::new();
    let mut skipped = Vec::new();
    let end = pool.stream(jobs, options, run, |job, record| {
        skipped.extend(runs.len() + skipped.len()..job.index);
        runs.push(record);
        Ok(())
    })?;
    skipped.extend(runs.len() + skipped.len()..jobs.len());
    Ok(BenchOutput { cancelled: end.cancelled, runs, skipped, summaries: end.summaries, threads: pool.threads() })
}

/// How many jobs one round of a streamed benchmark hands the pool: enough
/// that threads rarely wait at a round's end, few enough that the records
/// of a round are small and reach the sink soon.
const ROUND_JOBS: usize = 1024;

/// The end of a streamed benchmark.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamEnd {
    /// Jobs that ran (their records went to the sink).
    pub done: usize,
    /// Whether the cancellation flag stopped the benchmark before every job ran.
    pub cancelled: bool,
    /// One summary per (scenario, planner) over the finished runs, in job order.
    pub summaries: Vec<BenchSummary>,
}

/// A thread pool for benchmark jobs.
#[derive(Debug)]
pub struct JobPool {
    pool: rayon::ThreadPool,
}

impl JobPool {
    /// A pool of `threads` workers (0 = one per core, `RAYON_NUM_THREADS`
    /// honoured); more than [`MAX_THREADS`] is refused.
    pub fn new(threads: usize) -> Result<Self, SimError> {
        if threads > MAX_THREADS {
            return Err(SimError::TooManyThreads { threads, max: MAX_THREADS });
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| SimError::ThreadPool { threads, message: e.to_string() })?;
        Ok(Self { pool })
    }

    /// Worker threads the pool runs.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Runs every job of `jobs` with `run` and hands each record to `sink`
    /// in job order as soon as the jobs before it are done, so the records
    /// are identical for any thread count and a long benchmark's first
    /// records arrive at once. Jobs go to the pool in rounds of a few hundred;
    /// nothing proportional to the number of jobs is held apart from the
    /// summaries' metric values.
    ///
    /// Cancellation skips the jobs not yet started, and the records after
    /// the first skipped job are dropped too: the sink gets a prefix of the
    /// benchmark's records, whatever the thread count.
    ///
    /// The first job that fails stops the benchmark (jobs not yet started
    /// are skipped; the earliest failed job's error is returned, after the
    /// records before it went to the sink); a sink error stops it likewise.
    /// A panic inside `run` propagates to the caller.
    pub fn stream<J, F, S>(
        &self,
        jobs: &J,
        options: &BenchOptions<'_>,
        run: F,
        mut sink: S,
    ) -> Result<StreamEnd, SimError>
    where
        J: JobSource + ?Sized,
        F: Fn(&Job) -> Result<RunMetrics, SimError> + Sync,
        S: FnMut(&Job, RunMetrics) -> Result<(), SimError>,
    {
        let done = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        let total = jobs.len();
        let mut summaries = SummaryBuilder::default();
        let mut finished = 0;
        let mut cancelled = false;
        for start in (0..total).step_by(ROUND_JOBS) {
            let mut round: Vec<(Job, Option<Result<RunMetrics, SimError>>)> = self.pool.install(|| {
                (start..total.min(start + ROUND_JOBS))
                    .into_par_iter()
                    .with_max_len(1)
                    .map(|index| {
                        let job = jobs.job(index);
                        if failed.load(Ordering::Relaxed) || options.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                            return (job, None);
                        }
                        let result = run(&job);
                        if result.is_err() {
                            failed.store(true, Ordering::Relaxed);
                        }
                        let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                        if let Some(progress) = options.progress {
                            progress(Progress { done: finished, total, job_index: job.index });
                        }
                        (job, Some(result))
                    })
                    .collect()
            });
            // A failure makes the other threads skip the jobs they had not
            // started, earlier ones included: the first gap or failure in job
            // order then ends the benchmark with the earliest error, not as a
            // cancellation.
            let mut failure = round.iter_mut().find_map(|(_, result)| match result {
                Some(Err(_)) => result.take().and_then(Result::err),
                _ => None,
            });
            for (job, result) in round {
                match result {
                    // After the first skipped job nothing more reaches the
                    // sink, so what it got is a prefix of the whole output.
                    Some(_) if cancelled => {}
                    Some(record) => {
                        let record = record?;
                        summaries.push(&record);
                        finished += 1;
                        sink(&job, record)?;
                    }
                    None => match failure.take() {
                        Some(error) => return Err(error),
                        None => cancelled = true,
                    },
                }
            }
            if cancelled {
                break;
            }
        }
        Ok(StreamEnd { done: finished, cancelled, summaries: summaries.finish() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{CollisionKind, RunStatus};
    use crate::seed::{StreamId, stream_rng};
    use rand::{Rng, RngExt};
    use std::sync::Mutex;

    /// A deterministic stand-in for a mission: everything derives from the
    /// job's seed and names through the planner stream.
    fn fake_mission(job: &Job) -> RunMetrics {
        let mut rng = stream_rng(job.seed ^ ((job.planner_index as u64) << 32), StreamId::Planner);
        let mut m = RunMetrics::new(&job.scenario, &job.planner, job.run_index, job.seed);
        // Burn a variable amount of work so threads finish out of order.
        let spins = rng.random_range(0..2000u32);
        let mut acc = 0u64;
        for _ in 0..spins {
            acc = acc.wrapping_add(rng.next_u64());
        }
        m.status = match acc % 5 {
            0 => RunStatus::Collision,
            1 => RunStatus::PlannerFailed,
            _ => RunStatus::Reached,
        };
        if m.status == RunStatus::Collision {
            m.collisions = 1;
            m.collision_with = Some(CollisionKind::Static);
        }
        m.plans = rng.random_range(1..6);
        m.control_points = rng.random_range(5..40);
        m.distance = rng.random_range(100.0..400.0);
        m.distance_ratio = m.distance / 100.0;
        m.tree_size = rng.random_range(10..5000);
        m
    }

    fn ok_mission(job: &Job) -> Result<RunMetrics, SimError> {
        Ok(fake_mission(job))
    }

    /// Jobs from index 5 on fail at once; the earlier ones take `delay`.
    fn failing_from_job_5(delay: std::time::Duration) -> impl Fn(&Job) -> Result<RunMetrics, SimError> + Sync {
        move |job| {
            if job.index >= 5 {
                return Err(SimError::NoPlanner);
            }
            std::thread::sleep(delay);
            ok_mission(job)
        }
    }

    #[test]
    fn run_jobs_stops_at_the_first_failure_and_returns_its_error() {
        let jobs = make_jobs(&["A"], &["rrt"], 40, 3);
        let run = failing_from_job_5(std::time::Duration::ZERO);
        for threads in [1, 2] {
            assert_eq!(run_jobs(&jobs, &BenchOptions::new(threads), &run).unwrap_err(), SimError::NoPlanner);
        }
    }

    #[test]
    fn a_failure_that_makes_earlier_jobs_skip_is_an_error_not_a_cancellation() {
        // The early jobs are slow, so the other thread's failure lands while
        // they still have jobs to start.
        let jobs = make_jobs(&["A"], &["rrt"], 40, 3);
        let run = failing_from_job_5(std::time::Duration::from_millis(20));
        let mut sunk = Vec::new();
        let pool = JobPool::new(2).unwrap();
        let end = pool.stream(jobs.as_slice(), &BenchOptions::new(2), run, |job, _| {
            sunk.push(job.index);
            Ok(())
        });
        assert_eq!(end.unwrap_err(), SimError::NoPlanner);
        assert!(sunk.iter().copied().eq(0..sunk.len()), "records are a prefix: {sunk:?}");
    }

    #[test]
    fn run_jobs_reports_the_threads_it_ran() {
        let jobs = make_jobs(&["A"], &["rrt"], 2, 3);
        assert_eq!(run_jobs(&jobs, &BenchOptions::new(3), ok_mission).unwrap().threads, 3);
    }

    fn to_jsonl(out: &BenchOutput) -> String {
        let mut text = String::new();
        for r in &out.runs {
            text.push_str(&serde_json::to_string(r).unwrap());
            text.push('\n');
        }
        for s in &out.summaries {
            text.push_str(&serde_json::to_string(s).unwrap());
            text.push('\n');
        }
        text
    }

    #[test]
    fn run_jobs_refuses_more_threads_than_the_cap_before_any_work() {
        let jobs = make_jobs(&["A"], &["rrt"], 2, 0);
        let ran = AtomicUsize::new(0);
        let err = run_jobs(&jobs, &BenchOptions::new(MAX_THREADS + 1), |job| {
            ran.fetch_add(1, Ordering::Relaxed);
            ok_mission(job)
        })
        .unwrap_err();
        assert_eq!(err, SimError::TooManyThreads { threads: MAX_THREADS + 1, max: MAX_THREADS });
        assert_eq!(ran.load(Ordering::Relaxed), 0);
    }

    #[test]
    fn run_jobs_one_and_two_threads_give_identical_output() {
        let jobs = make_jobs(&["A", "B"], &["rrt", "rrt-star", "rrt-connect"], 12, 2024);
        let one = run_jobs(&jobs, &BenchOptions::new(1), ok_mission).unwrap();
        let two = run_jobs(&jobs, &BenchOptions::new(2), ok_mission).unwrap();
        let four = run_jobs(&jobs, &BenchOptions::new(4), ok_mission).unwrap();
        assert_eq!((&one.runs, &one.summaries), (&two.runs, &two.summaries));
        assert_eq!((&one.runs, &one.summaries), (&four.runs, &four.summaries));
        assert_eq!(to_jsonl(&one), to_jsonl(&two));
        assert_eq!(one.runs.len(), jobs.len());
        assert_eq!(one.summaries.len(), 6);
        for (job, record) in jobs.iter().zip(&one.runs) {
            assert_eq!(
                (&record.scenario, &record.planner, record.run_index),
                (&job.scenario, &job.planner, job.run_index)
            );
        }
        assert!(!one.cancelled && one.skipped.is_empty());
    }

    #[test]
    fn make_jobs_same_seed_for_every_planner_at_a_run_index() {
        let jobs = make_jobs(&["A"], &["rrt", "rrt-star"], 4, 9);
        for j in &jobs {
            assert_eq!(j.seed, run_seed(9, j.run_index));
        }
        assert_eq!(jobs[1].seed, jobs[5].seed);
        assert!(jobs.iter().enumerate().all(|(i, j)| j.index == i));
        assert!(make_jobs(&["A"], &["rrt"], 0, 9).is_empty());
    }

    #[test]
    fn run_jobs_reports_progress_for_every_job() {
        let jobs = make_jobs(&["A"], &["rrt", "rrt-star"], 10, 1);
        let seen = Mutex::new(Vec::new());
        let progress = |p: Progress| seen.lock().unwrap().push(p);
        let out = run_jobs(&jobs, &BenchOptions::new(2).with_progress(&progress), ok_mission).unwrap();
        assert_eq!(out.runs.len(), 20);
        let mut seen = seen.into_inner().unwrap();
        assert_eq!(seen.len(), 20);
        assert!(seen.iter().all(|p| p.total == 20));
        let mut dones: Vec<usize> = seen.iter().map(|p| p.done).collect();
        dones.sort_unstable();
        assert_eq!(dones, (1..=20).collect::<Vec<_>>());
        seen.sort_by_key(|p| p.job_index);
        assert_eq!(seen.iter().map(|p| p.job_index).collect::<Vec<_>>(), (0..20).collect::<Vec<_>>());
    }

    #[test]
    fn run_jobs_cancel_before_start_skips_everything() {
        let jobs = make_jobs(&["A"], &["rrt"], 5, 1);
        let cancel = AtomicBool::new(true);
        let out = run_jobs(&jobs, &BenchOptions::new(2).with_cancel(&cancel), ok_mission).unwrap();
        assert!(out.cancelled);
        assert!(out.runs.is_empty() && out.summaries.is_empty());
        assert_eq!(out.skipped, vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn run_jobs_cancel_midway_keeps_finished_runs_in_order() {
        let jobs = make_jobs(&["A"], &["rrt"], 50, 3);
        let cancel = AtomicBool::new(false);
        let run = |job: &Job| {
            if job.index == 9 {
                cancel.store(true, Ordering::Relaxed);
            }
            ok_mission(job)
        };
        let out = run_jobs(&jobs, &BenchOptions::new(1).with_cancel(&cancel), run).unwrap();
        // One thread runs jobs in order: 0..=9 finish, the flag stops the rest.
        assert!(out.cancelled);
        assert_eq!(out.runs.iter().map(|r| r.run_index).collect::<Vec<_>>(), (0..10).collect::<Vec<_>>());
        assert_eq!(out.skipped, (10..50).collect::<Vec<_>>());
        assert_eq!(out.summaries[0].runs, 10);

        cancel.store(false, Ordering::Relaxed);
        let two = run_jobs(&jobs, &BenchOptions::new(2).with_cancel(&cancel), run).unwrap();
        let mut indices: Vec<u64> = two.runs.iter().map(|r| r.run_index).collect();
        let sorted = {
            let mut s = indices.clone();
            s.sort_unstable();
            s
        };
        assert_eq!(indices, sorted, "records stay in job order");
        assert_eq!(indices, (0..indices.len() as u64).collect::<Vec<_>>(), "the records are a prefix");
        indices.extend(two.skipped.iter().map(|&i| i as u64));
        indices.sort_unstable();
        assert_eq!(indices, (0..50).collect::<Vec<_>>(), "every job is either run or skipped");
    }

    #[test]
    fn streaming_over_many_rounds_gives_run_jobs_records_in_order() {
        let list = JobList::new(&["A", "B"], &["rrt", "rrt-star"], RunIndices::all(3 * ROUND_JOBS as u64 / 4 + 7), 11);
        let jobs: Vec<Job> = (0..list.len()).map(|i| list.job(i)).collect();
        let collected = run_jobs(&jobs, &BenchOptions::new(1), ok_mission).unwrap();
        for threads in [1, 2] {
            let pool = JobPool::new(threads).unwrap();
            let mut streamed = Vec::new();
            let end = pool
                .stream(&list, &BenchOptions::new(threads), ok_mission, |job, record| {
                    assert_eq!(job.index, streamed.len(), "in job order");
                    streamed.push(record);
                    Ok(())
                })
                .unwrap();
            assert_eq!(streamed, collected.runs);
            assert_eq!((end.done, end.cancelled, &end.summaries), (jobs.len(), false, &collected.summaries));
        }
    }

    #[test]
    fn a_sink_error_stops_the_stream_with_that_error() {
        let list = JobList::new(&["A"], &["rrt"], RunIndices::all(3 * ROUND_JOBS as u64), 1);
        let pool = JobPool::new(2).unwrap();
        let ran = AtomicUsize::new(0);
        let run = |job: &Job| {
            ran.fetch_add(1, Ordering::Relaxed);
            ok_mission(job)
        };
        let mut taken = 0;
        let err = pool
            .stream(&list, &BenchOptions::new(2), run, |_, _| {
                taken += 1;
                if taken == 5 { Err(SimError::SinkStopped) } else { Ok(()) }
            })
            .unwrap_err();
        assert_eq!((err, taken), (SimError::SinkStopped, 5));
        assert_eq!(ran.load(Ordering::Relaxed), ROUND_JOBS, "no round starts after the sink stopped");
    }

    #[test]
    fn job_lists_of_shards_partition_the_whole_list() {
        for runs in 0..12u64 {
            let all = make_jobs(&["A", "B"], &["rrt", "rrt-star", "rrt-connect"], runs, 3);
            for count in 1..5u64 {
                let mut union: Vec<Job> = (0..count)
                    .flat_map(|index| {
                        let list = JobList::new(
                            &["A", "B"],
                            &["rrt", "rrt-star", "rrt-connect"],
                            RunIndices::shard(runs, index, count),
                            3,
                        );
                        (0..list.len()).map(move |i| list.job(i)).collect::<Vec<_>>()
                    })
                    .map(|job| Job { index: 0, ..job })
                    .collect();
                union.sort_by_key(|j| (j.scenario_index, j.planner_index, j.run_index));
                let expected: Vec<Job> = all.iter().map(|j| Job { index: 0, ..j.clone() }).collect();
                assert_eq!(union, expected, "runs {runs}, {count} shards");
            }
        }
    }
}
