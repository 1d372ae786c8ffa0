#include "app/cli/slurm_script.hpp"

#include <sstream>

#include "app/cli/inspect.hpp"  // UsageError
#include "app/sim/run.hpp"      // write_file_atomically

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

// An #SBATCH value must be one word: no blank, quote or newline ends up in a directive.
void check_word(const std::string& value, const std::string& option) {
  if (value.find_first_of(" \t\r\n'\"\\") != std::string::npos) {
    throw UsageError(option + " '" + value + "': expected one word (no blank, quote or backslash)");
  }
}

std::string joined(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words)
    line += (line.empty() ? "" : " ") + shell_quote(w);
  return line;
}

// `nsq merge OUT/shards/0 ... OUT/shards/N-1 --out OUT`, quoted for sh.
std::string merge_command(const SlurmJob& job) {
  std::vector<std::string> words{job.nsq.string(), "merge"};
  for (int i = 0; i < job.shards; ++i)
    words.push_back((job.out / "shards" / std::to_string(i)).string());
  words.push_back("--out");
  words.push_back(job.out.string());
  return joined(words);
}

// The options both jobs share (name aside).
std::string common_options(const SlurmJob& job) {
  std::string options = " --chdir=" + shell_quote(job.workdir.string());
  if (!job.partition.empty()) options += " --partition=" + job.partition;
  if (!job.time.empty()) options += " --time=" + job.time;
  return options;
}

}  // namespace

std::string shell_quote(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_./:%@+=,-") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word)
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string slurm_script(const SlurmJob& job) {
  check_word(job.partition, "--partition");
  check_word(job.time, "--time");
  check_word(job.name, "the job name");
  const std::string out = job.out.string();
  const std::string logs = (job.out / "logs").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by nsq: " << joined(job.command) << " as a Slurm job array of " << job.shards
    << " shards, and a merge job\n"
    << "# that starts once every shard has succeeded (afterok). Submit it with:\n"
    << "#   sbatch " << shell_quote((job.out / "slurm.sh").string()) << "\n"
    << "# Shard I writes " << out << "/shards/I, the merge writes " << out << ", logs: " << logs
    << ".\n"
    << "#SBATCH --job-name=" << job.name << "\n"
    << "#SBATCH --array=0-" << job.shards - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << job.cpus_per_task << "\n"
    << "#SBATCH --chdir=" << job.workdir.string() << "\n"
    << "#SBATCH --output=" << logs << "/shard-%a.log\n";
  if (!job.partition.empty()) s << "#SBATCH --partition=" << job.partition << "\n";
  if (!job.time.empty()) s << "#SBATCH --time=" << job.time << "\n";
  s << "set -eu\n"
    << "if [ -z \"${SLURM_ARRAY_TASK_ID:-}\" ]; then\n"
    << "  echo \"$0: a Slurm job array: submit it with sbatch $0\" >&2\n"
    << "  exit 2\n"
    << "fi\n"
    << "if [ \"$SLURM_ARRAY_TASK_ID\" = 0 ]; then\n"
    << "  sbatch --parsable --job-name=" << job.name << "-merge"
    << " --dependency=afterok:\"$SLURM_ARRAY_JOB_ID\" --kill-on-invalid-dep=yes"
    << common_options(job) << " --output=" << shell_quote(logs + "/merge.log")
    << " \\\n    --wrap=" << shell_quote(merge_command(job)) << "\n"
    << "fi\n"
    << "exec " << shell_quote(job.nsq.string()) << " " << joined(job.command) << " --jobs "
    << job.cpus_per_task << " --shard \"$SLURM_ARRAY_TASK_ID/" << job.shards << "\" --out "
    << shell_quote(out + "/shards/") << "\"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

fs::path write_slurm_script(const SlurmJob& job) {
  const std::string script = slurm_script(job);
  fs::create_directories(job.out / "logs");
  const fs::path path = job.out / "slurm.sh";
  write_file_atomically(path, script);
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  return path;
}

}  // namespace nsq::app
