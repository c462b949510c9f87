#include "worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <map>
#include <stdexcept>

namespace pileplan::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  int job = 0;
  pid_t pid = -1;
  int fd = -1;
  Clock::time_point started;
};

void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t w = ::write(fd, s.data() + off, s.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    off += static_cast<std::size_t>(w);
  }
}

// What ends a child's output: "ok" or "error: MESSAGE" on a line of its own after this.
constexpr const char* kEnd = "\n\x1e";

// The child: run the job, then its end mark; leave without running the parent's exit handlers
// or flushing its copies of the parent's buffers.
[[noreturn]] void child_main(int fd, int index, const Job& job) {
  std::string end = "ok";
  try {
    job(index, [fd](const std::string& text) { write_all(fd, text); });
  } catch (const std::exception& e) {
    end = std::string("error: ") + e.what();
  } catch (...) {
    end = "error: unknown exception";
  }
  write_all(fd, kEnd + end);
  ::close(fd);
  ::_exit(0);
}

}  // namespace

std::vector<JobResult> run_in_children(int n, int jobs, double deadline_seconds, const Job& job,
                                       const std::function<void(int, int)>& done) {
  std::vector<JobResult> results(static_cast<std::size_t>(std::max(n, 0)));
  std::map<int, Child> running;  // by fd
  std::map<int, std::string> buffers;
  int next = 0, finished = 0;
  jobs = std::max(jobs, 1);
  auto reap = [&](Child& c, bool killed) {
    if (killed) ::kill(c.pid, SIGKILL);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(c.fd);
    JobResult& r = results[static_cast<std::size_t>(c.job)];
    const std::string& text = buffers[c.fd];
    const std::size_t end = text.rfind(kEnd);
    r.output = text.substr(0, end);
    const std::string mark = end == std::string::npos ? "" : text.substr(end + 2);
    if (killed) {
      r.killed = true;
      r.error = "killed after " + std::to_string(deadline_seconds) + " s";
    } else if (mark == "ok") {
      r.finished = true;
    } else if (mark.rfind("error: ", 0) == 0) {
      r.error = mark.substr(7);
    } else {
      r.error = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                    : "ended without a result";
    }
    buffers.erase(c.fd);
    ++finished;
    if (done) done(finished, n);
  };
  while (finished < n) {
    while (next < n && static_cast<int>(running.size()) < jobs) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if (pid == 0) {
        ::close(fds[0]);
        child_main(fds[1], next, job);
      }
      ::close(fds[1]);
      running[fds[0]] = Child{next, pid, fds[0], Clock::now()};
      buffers[fds[0]];
      ++next;
    }
    std::vector<pollfd> polls;
    for (const auto& [fd, c] : running) polls.push_back({fd, POLLIN, 0});
    const int ready = ::poll(polls.data(), polls.size(), 200);
    if (ready < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    for (const auto& p : polls) {
      if (!(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t got = ::read(p.fd, buf, sizeof buf);
      if (got > 0) {
        buffers[p.fd].append(buf, static_cast<std::size_t>(got));
        continue;
      }
      if (got < 0 && errno == EINTR) continue;
      Child c = running[p.fd];  // end of the pipe: the child is done
      running.erase(p.fd);
      reap(c, false);
    }
    const auto now = Clock::now();
    for (auto it = running.begin(); it != running.end();) {
      if (std::chrono::duration<double>(now - it->second.started).count() > deadline_seconds) {
        Child c = it->second;
        it = running.erase(it);
        reap(c, true);
      } else {
        ++it;
      }
    }
  }
  return results;
}

}  // namespace pileplan::cli
