#include "experiments/mpi/MpiBatch.hpp"

#include <deque>
#include <stdexcept>
#include <string>

#include <mpi.h>
#include <nlohmann/json.hpp>

namespace cropline::experiments {
namespace {

enum Tag : int { kTask = 1, kStop = 2, kResult = 3, kError = 4 };

std::string encode(const RunOutcome& o, std::size_t point) {
  nlohmann::json j;
  j["point"] = point;
  j["replication"] = o.replication;
  j["seed"] = o.seed;
  j["wall_time_s"] = o.wall_time_s;
  j["events"] = o.events;
  j["kpis"] = o.kpis;
  j["states"] = o.machine_states;
  return j.dump();
}

RunOutcome decode(const std::string& text, const Sweep& sweep) {
  const nlohmann::json j = nlohmann::json::parse(text);
  RunOutcome o;
  o.point = &sweep.points.at(j["point"].get<std::size_t>());
  o.replication = j["replication"].get<std::uint64_t>();
  o.seed = j["seed"].get<std::uint64_t>();
  o.wall_time_s = j["wall_time_s"].get<double>();
  o.events = j["events"].get<std::uint64_t>();
  o.kpis = j["kpis"].get<std::vector<std::pair<std::string, double>>>();
  o.machine_states = j["states"].get<std::vector<std::tuple<std::string, std::string, double>>>();
  return o;
}

std::string receive_text(int source, int tag, MPI_Status& status) {
  int length = 0;
  MPI_Get_count(&status, MPI_CHAR, &length);
  std::string text(static_cast<std::size_t>(length), '\0');
  MPI_Recv(text.data(), length, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

MpiBatch::MpiBatch(int& argc, char**& argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiBatch::~MpiBatch() {
  MPI_Finalize();
}

BatchRunner::Executor MpiBatch::executor(const Sweep& sweep) {
  if (size_ == 1) return nullptr;
  return [this, &sweep](const std::vector<BatchRunner::Task>& tasks,
                        const std::function<void(RunOutcome &&)>& deliver) {
    std::deque<BatchRunner::Task> queue(tasks.begin(), tasks.end());
    std::size_t outstanding = tasks.size();
    auto send_task = [&](int worker) {
      const BatchRunner::Task t = queue.front();
      queue.pop_front();
      const std::uint64_t msg[2] = {t.point, t.replication};
      MPI_Send(msg, 2, MPI_UINT64_T, worker, kTask, MPI_COMM_WORLD);
    };
    for (int w = 1; w < size_ && !queue.empty(); ++w) send_task(w);
    while (outstanding > 0) {
      MPI_Status status;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
      const std::string text = receive_text(status.MPI_SOURCE, status.MPI_TAG, status);
      if (status.MPI_TAG == kError) {
        throw std::runtime_error("rank " + std::to_string(status.MPI_SOURCE) + ": " + text);
      }
      deliver(decode(text, sweep));
      --outstanding;
      if (!queue.empty()) send_task(status.MPI_SOURCE);
    }
  };
}

void MpiBatch::stop_workers() {
  for (int w = 1; w < size_; ++w) MPI_Send(nullptr, 0, MPI_CHAR, w, kStop, MPI_COMM_WORLD);
}

void MpiBatch::serve(const Sweep& sweep) {
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kStop) {
      MPI_Recv(nullptr, 0, MPI_CHAR, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return;
    }
    std::uint64_t msg[2];
    MPI_Recv(msg, 2, MPI_UINT64_T, 0, kTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string reply;
    int tag = kResult;
    try {
      const RunOutcome o = BatchRunner::execute(sweep.points.at(msg[0]), msg[1]);
      reply = encode(o, msg[0]);
    } catch (const std::exception& e) {
      reply = e.what();
      tag = kError;
    }
    MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
  }
}

}  // namespace cropline::experiments
