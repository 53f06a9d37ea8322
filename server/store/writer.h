// The single writer thread of the SQLite store (DESIGN.md, "Concurrency"): writes from every thread
// queue here and are applied in group commits, many operations in one transaction, so that one fsync
// makes a whole group durable. Each operation runs in its own savepoint: one that throws is rolled
// back alone and its caller gets the exception; the others commit. Callers are woken only after COMMIT
// returned, so an acknowledged write is durable.
// Thread-safety: submit() and run() are thread-safe; the Db is touched by the writer thread only.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>

#include "server/store/sqlite_db.h"

namespace st::server::store {

class Writer {
 public:
  // max_group: the most operations committed together (bounds latency of the first in a group).
  Writer(std::unique_ptr<Db> db, std::size_t max_group = 512);
  ~Writer();  // applies everything queued, then stops
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Runs f(db) on the writer thread inside a transaction and returns its result after the commit.
  template <class F>
  auto run(F f) -> std::invoke_result_t<F, Db&> {
    using T = std::invoke_result_t<F, Db&>;
    auto promise = std::make_shared<std::promise<T>>();
    auto future = promise->get_future();
    if constexpr (std::is_void_v<T>) {
      submit({[f](Db& db) mutable { f(db); }, [promise](std::exception_ptr e) {
                if (e) promise->set_exception(e);
                else promise->set_value();
              }});
    } else {
      auto result = std::make_shared<std::optional<T>>();
      submit({[f, result](Db& db) mutable { result->emplace(f(db)); },
              [promise, result](std::exception_ptr e) {
                if (e) promise->set_exception(e);
                else promise->set_value(std::move(**result));
              }});
    }
    return future.get();
  }

  std::size_t queued() const;
  std::uint64_t commits() const;  // group commits so far

 private:
  struct Op {
    std::function<void(Db&)> apply;
    std::function<void(std::exception_ptr)> done;
  };
  void submit(Op op);
  void loop();

  std::unique_ptr<Db> db_;
  std::size_t max_group_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Op> queue_;
  bool stopping_ = false;
  std::uint64_t commits_ = 0;
  std::thread thread_;
};

}  // namespace st::server::store
