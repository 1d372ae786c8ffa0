#pragma once
// `nsq sweep|batch ... --slurm N`: the Slurm job script that runs the command as a job array of
// N shards (`--shard I/N`) and merges them (`nsq merge`) in a job that waits for every shard
// to succeed (`--dependency=afterok`). README "Sweeps on a Slurm cluster".

#include <filesystem>
#include <string>
#include <vector>

namespace nsq::app {

struct SlurmJob {
  std::string name;               ///< the job's name (`nsq-<sweep name>`)
  std::filesystem::path nsq;      ///< the nsq binary the jobs run (absolute)
  std::filesystem::path workdir;  ///< where the jobs run (absolute; the files are relative to it)
  std::vector<std::string> command;  ///< nsq's arguments for one shard, before --shard/--out
  std::filesystem::path out;         ///< output folder of the merged result (absolute)
  int shards = 1;                    ///< N
  std::string partition;             ///< empty: the cluster's default
  std::string time;                  ///< Slurm --time of each job; empty: the partition's
  int cpus_per_task = 1;             ///< per shard; also its --jobs
};

/// A shell word that POSIX sh and bash read back as `word`: itself when it has only letters,
/// digits and _./:%@+=,- in it, else '...' with each ' written '\''.
std::string shell_quote(const std::string& word);

/// The script: submitted with `sbatch SCRIPT`, it is the array; its task 0 first submits the
/// merge job. Shard I writes OUT/shards/I, the merge writes OUT, logs go to OUT/logs.
/// UsageError for a partition or time Slurm could not read as one word.
std::string slurm_script(const SlurmJob& job);

/// Writes OUT/slurm.sh (executable) and creates OUT/logs, where Slurm writes the jobs' output
/// (it does not create that folder itself); returns the script's path.
std::filesystem::path write_slurm_script(const SlurmJob& job);

}  // namespace nsq::app
