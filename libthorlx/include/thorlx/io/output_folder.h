#pragma once
/// @file output_folder.h
/// The one output protocol of every tool: a run's files appear in its output
/// folder all together, or not at all.
///
/// - Files are written into a fresh staging folder beside the output folder
///   (same file system), each write and close checked.
/// - commit() moves them into the folder, replacing only files of the same names
///   and, of the files a previous commit wrote (listed in the folder's
///   `.thorlx-outputs`), those this one did not write again. Any other file in
///   the folder (the user's) is never touched. If a move fails, every move
///   already made is undone: the folder is as it was.
/// - Without commit (an error, an exception), the staging folder is removed and
///   the output folder was never touched.
/// - A lock file beside the folder (`.NAME.lock`, holding the writer's pid)
///   refuses a second writer while the first is alive.
/// - Names that would leave the folder (absolute, "..", empty) are refused.

#include <string>
#include <vector>

namespace thorlx::io {

/// Writes `text` to `path` so that it is either complete or absent: a temporary
/// sibling, every write and the close checked, then renamed over `path`.
/// `what` names the file in errors. @throws thorlx::Error naming the path and why.
void writeFileAtomically(const std::string& path, const std::string& text, const std::string& what);

/// A fresh name for a temporary file next to `path` (same folder).
std::string temporarySibling(const std::string& path);

class OutputFolder {
public:
    /// Opens a transaction on folder `dir` (created at commit if absent) for
    /// tool `tool` (named in the lock file and errors). @throws thorlx::Error when
    /// `dir` is a file, its parent cannot be made, or another writer holds the lock.
    OutputFolder(const std::string& dir, const std::string& tool);
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    /// The folder as the user named it.
    const std::string& folder() const { return dir_; }

    /// Where to write the output `name` (a relative path inside the folder, e.g.
    /// "ball1/summary.json" or "ball1/iso-mme"): its place in the staging folder,
    /// parent folders made. @throws thorlx::Error for a name that leaves the folder.
    std::string stage(const std::string& name);

    /// The staging folder itself, for a writer that fills a whole folder (its
    /// file names must stay inside, as stage() checks).
    const std::string& stagingRoot() const { return staging_; }

    /// Writes `text` as output `name`, every write and the close checked.
    void write(const std::string& name, const std::string& text);

    /// Moves every staged output into the folder (see the file comment). After
    /// it, the outputs are in place and the transaction is closed. @throws
    /// thorlx::Error (the folder as it was) when a move fails.
    void commit();

    /// The file every commit writes into the folder: what it put there.
    static constexpr const char* manifest_name = ".thorlx-outputs";

private:
    void release();
    std::string dir_, tool_, staging_, lock_;
    bool open_ = true;
};

/// Checks an output name given by a user or a data file (a scenario's name, a
/// test's name): one relative path component or several, none empty, "." or
/// "..", no leading '/', no NUL. `what` names the source in the error.
void checkOutputName(const std::string& name, const std::string& what);

}  // namespace thorlx::io
