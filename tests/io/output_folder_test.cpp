// The output protocol (thorlx/io/output_folder.h): a run's files appear in the
// folder together or not at all, the user's own files are never touched, a
// failed write (a full disk, here a file-size limit) or a move that cannot be
// made leaves the folder byte for byte as it was, a second writer is refused,
// and names that would leave the folder are errors.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "folder_snapshot.h"
#include "thorlx/error.h"
#include "thorlx/io/output_folder.h"

namespace fs = std::filesystem;
using thorlx::test::siblings;
using thorlx::test::snapshot;
using thorlx::Error;
using thorlx::io::OutputFolder;

namespace {

struct TempDir {
    fs::path path;
    TempDir() {
        char tmpl[] = "/tmp/thorlx-output-folder-XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~TempDir() { fs::remove_all(path); }
};

void writeText(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
}


std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(OutputFolder, ANewFolderAppearsWholeAtCommit) {
    TempDir t;
    const fs::path out = t.path / "deep" / "out";
    {
        OutputFolder f(out.string(), "test-tool");
        f.write("summary.json", "{}\n");
        f.write("ball1/channels.csv", "t\n0\n");
        EXPECT_FALSE(fs::exists(out)) << "nothing appears before commit";
        f.commit();
    }
    const auto files = snapshot(out);
    EXPECT_EQ(files.at("summary.json"), "{}\n");
    EXPECT_EQ(files.at("ball1/channels.csv"), "t\n0\n");
    EXPECT_NE(files.at(OutputFolder::manifest_name).find("ball1/channels.csv"), std::string::npos);
    EXPECT_EQ(siblings(t.path / "deep"), std::vector<std::string>{"out"}) << "no staging folder or lock left";
}

TEST(OutputFolder, AnExistingFolderKeepsTheUsersFilesAndLosesOnlyItsOwnStaleOnes) {
    TempDir t;
    const fs::path out = t.path / "out";
    writeText(out / "notes.txt", "mine");
    {
        OutputFolder f(out.string(), "test-tool");
        f.write("a.csv", "first a");
        f.write("b.csv", "first b");
        f.commit();
    }
    writeText(out / "c.csv", "mine too");
    {
        OutputFolder f(out.string(), "test-tool");
        f.write("a.csv", "second a");  // b.csv not written again: it was ours, it goes
        f.commit();
    }
    const auto files = snapshot(out);
    EXPECT_EQ(files.at("notes.txt"), "mine");
    EXPECT_EQ(files.at("c.csv"), "mine too");
    EXPECT_EQ(files.at("a.csv"), "second a");
    EXPECT_FALSE(files.count("b.csv"));
    EXPECT_EQ(siblings(t.path), std::vector<std::string>{"out"});
}

TEST(OutputFolder, WithoutCommitTheFolderIsAsItWas) {
    TempDir t;
    const fs::path out = t.path / "out";
    writeText(out / "summary.json", "old");
    writeText(out / "notes.txt", "mine");
    const auto before = snapshot(out);
    try {
        OutputFolder f(out.string(), "test-tool");
        f.write("summary.json", "new");
        throw std::runtime_error("the run failed");
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(snapshot(out), before);
    EXPECT_EQ(siblings(t.path), std::vector<std::string>{"out"});
}

// A full disk: writes above a file-size limit fail (EFBIG, SIGXFSZ ignored), in a
// child process so the limit stays there. The error names the file; nothing changes.
TEST(OutputFolder, AFailedWriteLeavesTheFolderAsItWas) {
    TempDir t;
    const fs::path out = t.path / "out";
    writeText(out / "summary.json", "old");
    const auto before = snapshot(out);
    int pipefd[2];
    ASSERT_EQ(pipe(pipefd), 0);
    const pid_t pid = fork();
    if (pid == 0) {
        close(pipefd[0]);
        signal(SIGXFSZ, SIG_IGN);
        rlimit lim{4096, 4096};
        setrlimit(RLIMIT_FSIZE, &lim);
        std::string msg = errorOf([&] {
            OutputFolder f(out.string(), "test-tool");
            f.write("small.txt", "fits");
            f.write("summary.json", std::string(100000, 'x'));
            f.commit();
        });
        (void)!write(pipefd[1], msg.data(), msg.size());
        _exit(0);
    }
    close(pipefd[1]);
    std::string msg;
    char buf[512];
    for (ssize_t n; (n = read(pipefd[0], buf, sizeof buf)) > 0;) msg.append(buf, std::size_t(n));
    close(pipefd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_NE(msg.find("summary.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot write"), std::string::npos) << msg;
    EXPECT_EQ(snapshot(out), before);
    EXPECT_EQ(siblings(t.path), std::vector<std::string>{"out"});
}

// A move that cannot be made (a folder where a file goes) undoes the moves made before it.
TEST(OutputFolder, AFailedCommitUndoesItsMoves) {
    TempDir t;
    const fs::path out = t.path / "out";
    writeText(out / "a.csv", "old a");
    writeText(out / "z.csv" / "inside", "a folder named like an output");
    const auto before = snapshot(out);
    const std::string e = errorOf([&] {
        OutputFolder f(out.string(), "test-tool");
        f.write("a.csv", "new a");
        f.write("z.csv", "new z");
        f.commit();
    });
    EXPECT_NE(e.find("z.csv"), std::string::npos) << e;
    EXPECT_EQ(snapshot(out), before);
    EXPECT_EQ(siblings(t.path), std::vector<std::string>{"out"});
}

TEST(OutputFolder, ASecondWriterIsRefusedAndAStaleLockIsTakenOver) {
    TempDir t;
    const fs::path out = t.path / "out";
    {
        OutputFolder first(out.string(), "tool-one");
        const std::string e = errorOf([&] { OutputFolder second(out.string(), "tool-two"); });
        EXPECT_NE(e.find("being written by another run"), std::string::npos) << e;
        EXPECT_NE(e.find("tool-one"), std::string::npos) << e;
        EXPECT_NE(e.find(std::to_string(getpid())), std::string::npos) << e;
    }
    // A lock whose writer is gone (a killed run) does not block the next one.
    const pid_t gone = fork();
    if (gone == 0) _exit(0);
    waitpid(gone, nullptr, 0);
    writeText(t.path / ".out.lock", std::to_string(gone) + " killed-tool\n");
    OutputFolder f(out.string(), "test-tool");
    f.write("x.txt", "x");
    f.commit();
    EXPECT_TRUE(fs::exists(out / "x.txt"));
    EXPECT_FALSE(fs::exists(t.path / ".out.lock"));
}

TEST(OutputFolder, NamesThatLeaveTheFolderAreRefused) {
    TempDir t;
    OutputFolder f((t.path / "out").string(), "test-tool");
    for (const char* bad : {"../escape.txt", "/etc/passwd", "a/../../b", "a//b", "", ".", "x/"}) {
        const std::string e = errorOf([&] { f.stage(bad); });
        EXPECT_NE(e.find("must stay inside the output folder"), std::string::npos) << bad << ": " << e;
    }
    EXPECT_NO_THROW(f.stage("ball1/iso-mme"));
    writeText(t.path / "plain", "a file");
    const std::string e2 = errorOf([&] { OutputFolder g((t.path / "plain").string(), "test-tool"); });
    EXPECT_NE(e2.find("is not a folder"), std::string::npos) << e2;
    EXPECT_FALSE(fs::exists(t.path / ".." / "escape.txt"));
}
