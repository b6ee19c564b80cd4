// The process boundary of the coldgas binary (issue 8): what an -o path may name, a write that
// fails part-way, standard output that cannot be written, a signal during a write, stale
// temporaries, a read-only output directory. Each test runs the binary as a user would, in a
// directory of its own; none touches a real device node (a FIFO, a symlink and, as root, a
// character device made with mknod in that directory stand in for them; /dev/full is opened only
// as the child's standard output, which is harmless).

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace output_test {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;  // the exit status, or 128 + the signal that ended it
  std::string output;
  std::string errors;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

int StatusOf(int raw) {
  if (WIFEXITED(raw)) return WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
  return -1;
}

/// How the child is set up between fork and exec.
struct ChildSetup {
  std::string stdout_path;          // empty: a file in the test's folder
  long file_size_limit_bytes = -1;  // RLIMIT_FSIZE, with SIGXFSZ ignored (write() then fails with EFBIG)
  bool default_sigxfsz = false;     // with the limit: SIGXFSZ at its default action, as a shell leaves it
  bool as_nobody = false;           // run with uid/gid 65534 (setpriv), for permission tests as root
  // HDF5 1.10 leaks the internals of a file whose close failed (H5F__dest on a failed flush:
  // unreachable, not ours to free); a sanitizer build's LeakSanitizer would report them at exit.
  // This suppresses leak reports from libhdf5 alone, in this child alone: by its module when
  // shared, by its functions (every HDF5 function is H5*) when linked in statically.
  std::string leak_suppressions;  // a suppressions file for LSAN_OPTIONS; empty: none
};

class OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() / fmt::format("coldgas_output_test_{}_{}", ::getpid(), test->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(folder_, fs::perms::owner_all, fs::perm_options::add, ignored);
    fs::remove_all(folder_, ignored);
  }

  /// Starts `PROGRAM ARGS...` (coldgas unless told) with its standard output and error in
  /// files; returns its pid.
  pid_t Start(const std::vector<std::string>& args, const ChildSetup& setup = {},
              const std::string& program = COLDGAS_BINARY) const {
    std::vector<std::string> argv;
    if (setup.as_nobody) {
      argv = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", program};
    } else {
      argv = {program};
    }
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string out = setup.stdout_path.empty() ? (folder_ / "stdout.txt").string() : setup.stdout_path;
    const std::string err = (folder_ / "stderr.txt").string();
    const pid_t pid = fork();
    if (pid == 0) {
      const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out_fd < 0 || err_fd < 0) _exit(120);
      dup2(out_fd, STDOUT_FILENO);
      dup2(err_fd, STDERR_FILENO);
      if (!setup.leak_suppressions.empty()) {
        setenv("LSAN_OPTIONS", ("suppressions=" + setup.leak_suppressions + ":print_suppressions=0").c_str(), 1);
      }
      signal(SIGINT, SIG_DFL);  // whatever the test runner ignores
      signal(SIGTERM, SIG_DFL);
      if (setup.file_size_limit_bytes >= 0) {
        signal(SIGXFSZ, setup.default_sigxfsz ? SIG_DFL : SIG_IGN);
        const rlimit limit{static_cast<rlim_t>(setup.file_size_limit_bytes),
                           static_cast<rlim_t>(setup.file_size_limit_bytes)};
        setrlimit(RLIMIT_FSIZE, &limit);
      }
      std::vector<char*> raw;
      for (auto& arg : argv) raw.push_back(arg.data());
      raw.push_back(nullptr);
      execv(raw[0], raw.data());
      _exit(121);
    }
    return pid;
  }

  RunResult Wait(pid_t pid) const {
    int raw = 0;
    waitpid(pid, &raw, 0);
    RunResult run;
    run.status = StatusOf(raw);
    run.errors = ReadAll(folder_ / "stderr.txt");
    run.output = ReadAll(folder_ / "stdout.txt");
    return run;
  }

  RunResult Coldgas(const std::vector<std::string>& args, const ChildSetup& setup = {}) const {
    return Wait(Start(args, setup));
  }

  /// A plotting script (tools/NAME) with the system python, as a user runs it.
  RunResult Plot(const std::string& script, std::vector<std::string> args, const ChildSetup& setup = {}) const {
    args.insert(args.begin(), std::string(COLDGAS_SOURCE_DIR) + "/tools/" + script);
    return Wait(Start(args, setup, "/usr/bin/python3"));
  }

  /// The names in the test's folder other than the child's stdout/stderr files.
  std::vector<std::string> Listing(const fs::path& dir) const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name != "stdout.txt" && name != "stderr.txt") names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  std::vector<std::string> Temporaries(const fs::path& dir) const {
    std::vector<std::string> found;
    for (const auto& name : Listing(dir)) {
      if (name.ends_with(".tmp")) found.push_back(name);
    }
    return found;
  }

  std::string File(const std::string& name) const { return (folder_ / name).string(); }

  const std::string scenario_ = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml";
  fs::path folder_;
};

/// The simulate and sweep commands writing to `target`, as argument lists.
std::vector<std::vector<std::string>> Writers(const std::string& scenario, const std::string& target) {
  return {{"simulate", scenario, "-o", target, "-q"},
          {"sweep", scenario, "--vary", "design.thrust_N=0.5:1:2", "--no-progress", "-q", "-o", target}};
}

/// Every command that writes a file, without its -o: the target's name and the arguments.
struct WritingCommand {
  std::string name;
  std::vector<std::string> args;
};
std::vector<WritingCommand> WritingCommands(const std::string& scenario) {
  const std::string root = COLDGAS_SOURCE_DIR;
  const std::string montecarlo = root + "/scenarios/montecarlo.toml";
  const std::string haque = root + "/scenarios/validation/haque1992_I1.toml";
  return {
      {"run.h5", {"simulate", scenario, "--set", "simulation.corrections=20"}},
      {"mc.h5", {"montecarlo", montecarlo, "--runs", "20", "--no-progress", "--set", "simulation.corrections=20"}},
      {"report.html", {"report", scenario, "--no-studies"}},
      {"design.script", {"export", "gmat", scenario}},
      {"thruster.json", {"export", "basilisk", scenario}},
      {"i1.h5", {"blowdown", haque}},
      {"sweep.h5", {"sweep", scenario, "--vary", "design.thrust_N=0.4:2.0:9", "--no-progress"}},
      {"sweep.csv", {"sweep", scenario, "--vary", "design.thrust_N=0.4:2.0:33", "--no-progress"}},
  };
}

bool IsHdf5File(const fs::path& path) {
  const std::string head = ReadAll(path).substr(0, 8);
  return head == std::string("\x89HDF\r\n\x1a\n", 8);
}

// ---------------------------------------------------------------------------------------------
// 1. An output path must not replace what it names unless that is a regular file.

TEST_F(OutputTest, FifoTargetIsRefusedUpFrontAndLeftAlone) {
  const std::string fifo = File("fifo.h5");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& args : Writers(scenario_, fifo)) {
    const RunResult run = Coldgas(args);
    EXPECT_EQ(run.status, 2) << args[0] << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "not a regular file")) << run.errors;
    EXPECT_EQ(run.output, "") << args[0];
    EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo))) << args[0];
    EXPECT_EQ(Listing(folder_), std::vector<std::string>{"fifo.h5"});
  }
}

TEST_F(OutputTest, CharacterDeviceTargetIsRefusedUpFrontAndLeftAlone) {
  const std::string device = File("device.h5");
  // The numbers of /dev/null (1, 3): a write to it could do no harm, and none should happen.
  if (mknod(device.c_str(), S_IFCHR | 0600, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot make a character device here (mknod needs root and CAP_MKNOD): "
                 << std::strerror(errno);
  }
  for (const auto& args : Writers(scenario_, device)) {
    const RunResult run = Coldgas(args);
    EXPECT_EQ(run.status, 2) << args[0] << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "not a regular file")) << run.errors;
    EXPECT_TRUE(fs::is_character_file(fs::symlink_status(device))) << args[0];
    EXPECT_EQ(Listing(folder_), std::vector<std::string>{"device.h5"});
  }
}

// The symlink policy: a link is followed; what it finally names must be a regular file or not
// exist (in an existing, writable directory). The file it names is replaced, the link stays.
TEST_F(OutputTest, SymlinkIsWrittenThroughAndKept) {
  fs::create_directories(folder_ / "runs");
  std::ofstream(folder_ / "runs" / "target.h5") << "old";
  fs::create_symlink("runs/target.h5", folder_ / "latest.h5");
  const RunResult run = Coldgas({"simulate", scenario_, "-o", File("latest.h5"), "-q"});
  EXPECT_EQ(run.status, 0) << run.errors;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder_ / "latest.h5")));
  EXPECT_EQ(fs::read_symlink(folder_ / "latest.h5"), "runs/target.h5");
  EXPECT_TRUE(IsHdf5File(folder_ / "runs" / "target.h5"));
  EXPECT_EQ(Listing(folder_), (std::vector<std::string>{"latest.h5", "runs"}));
  EXPECT_EQ(Listing(folder_ / "runs"), std::vector<std::string>{"target.h5"});
  EXPECT_TRUE(Contains(run.output, "Result file: " + File("latest.h5"))) << run.output;
}

TEST_F(OutputTest, DanglingSymlinkCreatesTheFileItNames) {
  fs::create_symlink("made.csv", folder_ / "link.csv");
  const RunResult run =
      Coldgas({"sweep", scenario_, "--vary", "design.thrust_N=0.5:1:2", "--no-progress", "-q", "-o", File("link.csv")});
  EXPECT_EQ(run.status, 0) << run.errors;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(folder_ / "link.csv")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(folder_ / "made.csv")));
  EXPECT_TRUE(ReadAll(folder_ / "made.csv").starts_with("thrust_N,solved,feasible,"));
}

TEST_F(OutputTest, SymlinkToAFifoIsRefused) {
  ASSERT_EQ(mkfifo(File("fifo").c_str(), 0600), 0);
  fs::create_symlink("fifo", folder_ / "link.h5");
  for (const auto& args : Writers(scenario_, File("link.h5"))) {
    const RunResult run = Coldgas(args);
    EXPECT_EQ(run.status, 2) << args[0] << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "not a regular file")) << run.errors;
    EXPECT_TRUE(fs::is_fifo(fs::symlink_status(File("fifo"))));
    EXPECT_TRUE(fs::is_symlink(fs::symlink_status(File("link.h5"))));
  }
}

// A read-only directory is bad input found before the work (exit 2), not after a whole sweep.
TEST_F(OutputTest, ReadOnlyDirectoryIsRefusedUpFront) {
  const fs::path locked = folder_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  // Root writes through permission bits: run the child as nobody then (the binary and the
  // scenarios are world-readable; its stdout and stderr are opened before it drops root).
  ChildSetup setup;
  setup.as_nobody = geteuid() == 0;
  for (const auto& args : Writers(scenario_, (locked / "out.h5").string())) {
    const RunResult run = Coldgas(args, setup);
    if (run.status == 121) GTEST_SKIP() << "cannot run the child as nobody (setpriv)";
    EXPECT_EQ(run.status, 2) << args[0] << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "not writable")) << run.errors;
    EXPECT_EQ(run.output, "") << args[0];  // refused before any report
    EXPECT_TRUE(fs::is_empty(locked));
  }
}

// ---------------------------------------------------------------------------------------------
// 2. A write that fails part-way: exit 1 with the message, no temporary, the target untouched.

TEST_F(OutputTest, WriteFailingPartWayExitsOneAndLeavesTheTargetAlone) {
  struct Case {
    std::vector<std::string> args;
    long limit_bytes;  // below the file's size
  };
  const std::string target = File("result.h5");
  const std::vector<Case> cases = {
      {{"simulate", scenario_, "-o", target, "--set", "simulation.output=full", "-q"}, 100 * 1024},  // 470 KB
      {{"simulate", scenario_, "-o", target, "-q"}, 20 * 1024},                                       // 180 KB
      {{"sweep", scenario_, "--vary", "design.thrust_N=0.4:2.0:9", "--no-progress", "-q", "-o", target}, 20 * 1024},
      {{"sweep", scenario_, "--vary", "design.thrust_N=0.4:2.0:9", "--no-progress", "-q", "-o", File("result.csv")},
       4 * 1024},
  };
  std::ofstream(folder_ / "hdf5.supp") << "leak:libhdf5_serial.so\nleak:^H5\n";
  for (const Case& c : cases) {
    std::ofstream(target) << "old";
    std::ofstream(File("result.csv")) << "old";
    ChildSetup setup;
    setup.file_size_limit_bytes = c.limit_bytes;
    setup.leak_suppressions = File("hdf5.supp");
    const RunResult run = Coldgas(c.args, setup);
    EXPECT_EQ(run.status, 1) << c.args[0] << " " << c.args.back() << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "cannot write")) << run.errors;
    EXPECT_EQ(ReadAll(target), "old");
    EXPECT_EQ(ReadAll(File("result.csv")), "old");
    EXPECT_EQ(Temporaries(folder_), std::vector<std::string>{}) << c.args[0];
  }
}

// Issue 20 items 4 and 5: under `ulimit -f` a shell leaves SIGXFSZ at its default action, which
// ends the process (status 128 + 25) with no message and the temporary left behind. Every command
// that writes a file ignores SIGXFSZ, so the write fails with EFBIG: exit 1, a message naming the
// file given to -o and the reason (strerror(EFBIG), "File too large"), no HDF5 error stack, no
// temporary. 2 KB is below each file (the smallest, export gmat's, is 3.9 KB) and above what -q
// leaves on standard error.
TEST_F(OutputTest, FileSizeLimitWithTheDefaultSignalExitsOneNamingTheFileAndTheReason) {
  std::ofstream(folder_ / "hdf5.supp") << "leak:libhdf5_serial.so\nleak:^H5\n";
  for (const WritingCommand& c : WritingCommands(scenario_)) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"-q", "-o", File(c.name)});
    ChildSetup setup;
    setup.file_size_limit_bytes = 2048;
    setup.default_sigxfsz = true;
    setup.leak_suppressions = File("hdf5.supp");
    const RunResult run = Coldgas(args, setup);
    EXPECT_EQ(run.status, 1) << c.name << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, fmt::format("cannot write '{}'", File(c.name)))) << c.name << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, std::strerror(EFBIG))) << c.name << ": " << run.errors;
    EXPECT_FALSE(Contains(run.errors, "HDF5-DIAG")) << c.name << ": " << run.errors;
    EXPECT_FALSE(Contains(run.errors, "infinite loop")) << c.name << ": " << run.errors;
    EXPECT_FALSE(Contains(run.errors, ".tmp")) << c.name << ": the message names the temporary: " << run.errors;
    EXPECT_EQ(Listing(folder_), std::vector<std::string>{"hdf5.supp"}) << c.name;
  }
}

// Issue 20 item 6: a directory that access() calls writable but where no file can be made (sysfs,
// procfs; root passes every permission check there) is bad input found up front, exit 2.
TEST_F(OutputTest, DirectoryWhereNoFileCanBeMadeIsRefusedUpFront) {
  if (!fs::is_directory("/sys") || faccessat(AT_FDCWD, "/sys", W_OK | X_OK, AT_EACCESS) != 0) {
    GTEST_SKIP() << "/sys is not a directory access() calls writable here (not root?)";
  }
  for (const WritingCommand& c : WritingCommands(scenario_)) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"-q", "-o", "/sys/" + c.name});
    const RunResult run = Coldgas(args);
    EXPECT_EQ(run.status, 2) << c.name << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "cannot create a file in '/sys'")) << c.name << ": " << run.errors;
    EXPECT_EQ(run.output, "") << c.name;  // refused before any work
    EXPECT_FALSE(fs::exists("/sys/" + c.name));
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Standard output that cannot be written is a failure (exit 1), not a silent success.

TEST_F(OutputTest, UnwritableStandardOutputExitsOne) {
  const std::vector<std::vector<std::string>> commands = {
      {"size", scenario_, "--json"},
      {"size", scenario_},
      {"select", scenario_, std::string(COLDGAS_SOURCE_DIR) + "/scenarios/inpe3638/case08.toml"},
      {"simulate", scenario_, "--json", "-q"},
      {"sweep", scenario_, "--vary", "design.thrust_N=0.5:1:2", "--no-progress", "-q"},
      {"--help"},
      {"sweep", "--help"},
      {"--version"},
  };
  ChildSetup setup;
  setup.stdout_path = "/dev/full";  // opened for writing as the child's stdout only
  for (const auto& args : commands) {
    const RunResult run = Coldgas(args, setup);
    EXPECT_EQ(run.status, 1) << args[0] << " " << args.back() << ": " << run.errors;
    EXPECT_TRUE(Contains(run.errors, "cannot write standard output")) << run.errors;
  }
}

// ---------------------------------------------------------------------------------------------
// Also: a signal during simulate -o removes the temporary; a later run removes the stale
// temporaries of dead processes (and only those).

TEST_F(OutputTest, TerminatingSignalRemovesTheTemporary) {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    // 10^5 corrections: long enough (seconds) to be caught while writing.
    const pid_t pid = Start({"simulate", scenario_, "-o", File("long.h5"), "-q", "--set", "mission.corrections=100000",
                             "--set", "mission.duration_days=36525"});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    const std::string temporary = fmt::format(".long.h5.{}.1.tmp", pid);
    while (!fs::exists(folder_ / temporary) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(fs::exists(folder_ / temporary)) << "no temporary appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // inside the replay
    kill(pid, signal_number);
    const RunResult run = Wait(pid);
    EXPECT_EQ(run.status, 128 + signal_number) << run.errors;  // ended by the signal, as it asked
    EXPECT_EQ(Temporaries(folder_), std::vector<std::string>{}) << strsignal(signal_number);
    EXPECT_FALSE(fs::exists(File("long.h5")));
  }
}

TEST_F(OutputTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const pid_t dead = fork();  // a process that has surely ended: its pid is free
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = fmt::format(".run.h5.{}.1.tmp", dead);
  const std::string live = fmt::format(".run.h5.{}.1.tmp", getpid());  // this test is alive
  const std::string other = fmt::format(".other.h5.{}.1.tmp", dead);   // another target's
  for (const auto& name : {stale, live, other}) std::ofstream(folder_ / name) << "partial";
  const RunResult run = Coldgas({"simulate", scenario_, "-o", File("run.h5"), "-q"});
  EXPECT_EQ(run.status, 0) << run.errors;
  EXPECT_EQ(Listing(folder_), (std::vector<std::string>{other, live, "run.h5"}));
}

// ---------------------------------------------------------------------------------------------
// The plotting scripts write their images by the same rules (tools/plot_common.py).

TEST_F(OutputTest, PlotImagesFollowTheSameRules) {
  const std::string sweep = File("sweep.h5");
  ASSERT_EQ(Coldgas({"sweep", scenario_, "--vary", "design.thrust_N=0.5:1:3", "--no-progress", "-q", "-o", sweep})
                .status,
            0);
  // A FIFO: refused before drawing, left alone.
  ASSERT_EQ(mkfifo(File("fifo.png").c_str(), 0600), 0);
  RunResult run = Plot("plot_sweep.py", {sweep, "-o", File("fifo.png")});
  EXPECT_EQ(run.status, 2) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "not a regular file")) << run.errors;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(File("fifo.png"))));
  // A symlink: the file it names is replaced, the link stays.
  std::ofstream(File("real.png")) << "old";
  fs::create_symlink("real.png", folder_ / "link.png");
  run = Plot("plot_sweep.py", {sweep, "-o", File("link.png")});
  EXPECT_EQ(run.status, 0) << run.errors;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(File("link.png"))));
  EXPECT_EQ(ReadAll(File("real.png")).substr(1, 3), "PNG");
  // A write failing part-way (a 4 KB file-size limit; the image is ~60 KB): exit 1, the old
  // image untouched, no temporary.
  std::ofstream(File("out.png")) << "old";
  ChildSetup small;
  small.file_size_limit_bytes = 4 * 1024;
  run = Plot("plot_sweep.py", {sweep, "-o", File("out.png")}, small);
  EXPECT_EQ(run.status, 1) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "cannot write")) << run.errors;
  EXPECT_EQ(ReadAll(File("out.png")), "old");
  EXPECT_EQ(Temporaries(folder_), std::vector<std::string>{});
  // Standard output that cannot be written (the script prints the image's path).
  ChildSetup full;
  full.stdout_path = "/dev/full";
  run = Plot("plot_sweep.py", {sweep, "-o", File("ok.png")}, full);
  EXPECT_EQ(run.status, 1) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "cannot write standard output")) << run.errors;
}

}  // namespace
