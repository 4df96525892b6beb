#include "thorlx/io/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "io/text.h"
#include "thorlx/error.h"

namespace fs = std::filesystem;

namespace thorlx::io {

namespace {

// Writes all of `text` to `path` with POSIX calls, each checked (a full disk
// shows at write or at close). False with `why` set on failure.
bool writeAll(const std::string& path, const std::string& text, std::string& why) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        why = std::strerror(errno);
        return false;
    }
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            why = n < 0 ? std::strerror(errno) : "short write";
            ::close(fd);
            return false;
        }
        p += n;
        left -= std::size_t(n);
    }
    if (::close(fd) != 0) {
        why = std::string("close: ") + std::strerror(errno);
        return false;
    }
    return true;
}

std::vector<std::string> readManifest(const fs::path& file) {
    std::vector<std::string> names;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') names.push_back(line);
    return names;
}

bool processAlive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

}  // namespace

std::string temporarySibling(const std::string& path) {
    const fs::path p(path);
    return (p.parent_path() / ("." + p.filename().string() + "." + text::randomTag() + ".tmp")).string();
}

void writeFileAtomically(const std::string& path, const std::string& content, const std::string& what) {
    const std::string tmp = temporarySibling(path);
    std::string why;
    if (!writeAll(tmp, content, why)) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error("cannot write " + what + " '" + path + "': " + why);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignore;
        fs::remove(tmp, ignore);
        throw Error("cannot write " + what + " '" + path + "': " + ec.message());
    }
}

void checkOutputName(const std::string& name, const std::string& what) {
    auto bad = [&](const std::string& why) {
        throw Error(what + ": the name '" + name + "' " + why + " (a name must stay inside the output folder)");
    };
    if (name.empty()) bad("is empty");
    if (name.find('\0') != std::string::npos) bad("contains a NUL character");
    if (name[0] == '/') bad("is an absolute path");
    std::istringstream parts(name);
    for (std::string part; std::getline(parts, part, '/');) {
        if (part.empty()) bad("has an empty path component");
        if (part == "." || part == "..") bad("has a '" + part + "' component");
    }
    if (name.back() == '/') bad("ends with '/'");
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& tool) : dir_(dir), tool_(tool) {
    if (dir.empty()) throw Error(tool + ": the output folder name is empty");
    const fs::path d = fs::absolute(dir).lexically_normal();
    const fs::path target = d.filename().empty() ? d.parent_path() : d;
    std::error_code ec;
    if (fs::exists(target, ec) && !fs::is_directory(target, ec))
        throw Error(tool + ": output folder '" + dir + "' exists and is not a folder");
    const fs::path parent = target.parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw Error(tool + ": cannot make the folder '" + parent.string() + "' for output '" + dir + "': " + ec.message());
    lock_ = (parent / ("." + target.filename().string() + ".lock")).string();
    for (int attempt = 0;; ++attempt) {
        const int fd = ::open(lock_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd >= 0) {
            const std::string who = std::to_string(long(::getpid())) + " " + tool + "\n";
            const bool ok = ::write(fd, who.data(), who.size()) == ssize_t(who.size());
            ::close(fd);
            if (!ok) {
                ::unlink(lock_.c_str());
                throw Error(tool + ": cannot write the lock file '" + lock_ + "' for output '" + dir + "'");
            }
            break;
        }
        if (errno != EEXIST) throw Error(tool + ": cannot make the lock file '" + lock_ + "': " + std::strerror(errno));
        long pid = 0;
        std::string holder;
        {
            std::ifstream in(lock_);
            in >> pid >> holder;
        }
        if (processAlive(pid) || attempt > 0)
            throw Error(tool + ": output folder '" + dir + "' is being written by another run (" +
                        (holder.empty() ? "a tool" : holder) + ", pid " + std::to_string(pid) + "; lock file '" + lock_ +
                        "'): wait for it, or choose another folder");
        ::unlink(lock_.c_str());  // its writer is gone: a stale lock
    }
    staging_ = (parent / ("." + target.filename().string() + ".staging-" + text::randomTag())).string();
    fs::create_directory(staging_, ec);
    if (ec) {
        ::unlink(lock_.c_str());
        throw Error(tool + ": cannot make the staging folder '" + staging_ + "': " + ec.message());
    }
    dir_ = target.string();
}

OutputFolder::~OutputFolder() { release(); }

void OutputFolder::release() {
    if (!open_) return;
    open_ = false;
    std::error_code ec;
    fs::remove_all(staging_, ec);
    ::unlink(lock_.c_str());
}

std::string OutputFolder::stage(const std::string& name) {
    if (!open_) throw Error(tool_ + ": output '" + name + "' staged after the folder was committed");
    checkOutputName(name, tool_ + ": output");
    const fs::path p = fs::path(staging_) / name;
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw Error(tool_ + ": cannot make the folder for output '" + name + "': " + ec.message());
    return p.string();
}

void OutputFolder::write(const std::string& name, const std::string& content) {
    const std::string path = stage(name);
    std::string why;
    if (!writeAll(path, content, why))
        throw Error(tool_ + ": cannot write '" + (fs::path(dir_) / name).string() + "': " + why);
}

void OutputFolder::commit() {
    if (!open_) throw Error(tool_ + ": output folder '" + dir_ + "' committed twice");
    // What this run wrote, relative to the staging folder (files only; folders follow).
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(staging_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
        if (it->is_regular_file()) files.push_back(fs::relative(it->path(), staging_).string());
    if (ec) throw Error(tool_ + ": cannot list the staged outputs in '" + staging_ + "': " + ec.message());
    std::sort(files.begin(), files.end());
    std::string manifest = "# the files " + tool_ + " wrote here last (libthorlx output protocol)\n";
    for (const std::string& f : files) manifest += f + "\n";
    {
        std::string why;
        if (!writeAll((fs::path(staging_) / manifest_name).string(), manifest, why))
            throw Error(tool_ + ": cannot write the output list for '" + dir_ + "': " + why);
    }
    files.push_back(manifest_name);

    if (!fs::exists(dir_, ec)) {  // a new folder: it appears whole, in one rename
        fs::rename(staging_, dir_, ec);
        if (ec) throw Error(tool_ + ": cannot move the outputs into '" + dir_ + "': " + ec.message());
        staging_.clear();
        release();
        return;
    }

    // An existing folder: file by file, each replaced file kept aside until all are in.
    const fs::path backup = fs::path(staging_) / ".thorlx-replaced";
    struct Move { fs::path from, to; };
    std::vector<Move> done;        // to undo, in reverse
    std::vector<fs::path> made;    // folders made in the output folder
    auto undo = [&] {
        std::error_code e;
        for (auto m = done.rbegin(); m != done.rend(); ++m) fs::rename(m->to, m->from, e);
        for (auto d = made.rbegin(); d != made.rend(); ++d) fs::remove(*d, e);
    };
    auto move = [&](const fs::path& from, const fs::path& to) {
        std::error_code e;
        for (fs::path p = to.parent_path(); !fs::exists(p, e); p = p.parent_path()) made.push_back(p);
        std::sort(made.begin(), made.end());
        made.erase(std::unique(made.begin(), made.end()), made.end());
        fs::create_directories(to.parent_path(), e);
        if (!e) fs::rename(from, to, e);
        if (e) {
            undo();
            throw Error(tool_ + ": cannot move '" + from.string() + "' to '" + to.string() + "' (" + e.message() +
                        "); the output folder '" + dir_ + "' is as it was");
        }
        done.push_back({from, to});
    };
    const std::set<std::string> now(files.begin(), files.end());
    std::vector<std::string> stale;  // written by a previous commit, not by this one
    for (const std::string& f : readManifest(fs::path(dir_) / manifest_name)) {
        try {
            checkOutputName(f, "");
        } catch (const Error&) {
            continue;  // a line that leaves the folder is not ours to remove
        }
        if (!now.count(f) && fs::is_regular_file(fs::path(dir_) / f, ec)) stale.push_back(f);
    }
    for (const std::string& f : files) {
        const fs::path target = fs::path(dir_) / f;
        if (fs::is_directory(target, ec)) {
            undo();
            throw Error(tool_ + ": cannot write '" + target.string() + "': a folder of that name is in the way");
        }
        if (fs::exists(target, ec)) move(target, backup / f);
        move(fs::path(staging_) / f, target);
    }
    for (const std::string& f : stale) move(fs::path(dir_) / f, backup / f);
    release();  // the replaced files go with the staging folder
}

}  // namespace thorlx::io
