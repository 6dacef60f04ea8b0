#include "ident/batch/item_dispatch.h"

#include <algorithm>

#include "ident/core/number_text.h"

namespace hydroid::batch {

ItemDispatch::ItemDispatch(std::size_t items, const std::vector<int>& workers, double timeout, double now)
    : timeout_(timeout), outcomes_(items), finished_(items, false), lost_with_(items) {
  for (int rank : workers) workers_.push_back({rank, State::kStarting, 0, now});
  for (std::size_t i = 0; i < items; ++i) pending_.push_back(i);
}

ItemDispatch::Worker* ItemDispatch::find(int rank) {
  for (Worker& w : workers_)
    if (w.rank == rank) return &w;
  return nullptr;
}

const ItemDispatch::Worker* ItemDispatch::find(int rank) const {
  for (const Worker& w : workers_)
    if (w.rank == rank) return &w;
  return nullptr;
}

std::string ItemDispatch::ranks_text(const std::vector<int>& ranks) {
  std::string text = ranks.size() == 1 ? "rank " : "ranks ";
  for (std::size_t k = 0; k < ranks.size(); ++k) {
    if (k > 0) text += k + 1 == ranks.size() ? " and " : ", ";
    text += std::to_string(ranks[k]);
  }
  return text;
}

void ItemDispatch::heard(int rank, double now) {
  Worker* w = find(rank);
  if (w != nullptr && w->state != State::kLost) w->last_heard = std::max(w->last_heard, now);
}

void ItemDispatch::ready(int rank) {
  Worker* w = find(rank);
  if (w != nullptr && w->state == State::kStarting) w->state = State::kWaiting;
}

bool ItemDispatch::finished(int rank, std::size_t item, const ItemOutcome& outcome) {
  Worker* w = find(rank);
  const bool from_lost_rank = w == nullptr || w->state == State::kLost;
  if (!from_lost_rank && w->state == State::kRunning && w->item == item) w->state = State::kWaiting;
  if (item >= outcomes_.size() || finished_[item]) return false;
  ItemOutcome& o = outcomes_[item];
  o = outcome;
  const std::vector<int>& lost = lost_with_[item];
  if (from_lost_rank) {
    o.note = "rank " + std::to_string(rank) + " finished it after it had been given up as lost (silent for more than " +
             message_number(timeout_, 3) + " s)";
  } else if (!lost.empty()) {
    o.note = "retried on rank " + std::to_string(rank) + ": " + ranks_text(lost) +
             " stopped responding while running it";
  }
  finished_[item] = true;
  ++finished_count_;
  return true;
}

std::vector<ItemDispatch::Order> ItemDispatch::orders() {
  std::vector<Order> out;
  for (Worker& w : workers_) {
    if (w.state != State::kWaiting) continue;
    // Pending items that finished meanwhile (a lost rank reported after all) are not run again.
    while (!pending_.empty() && finished_[pending_.front()]) pending_.pop_front();
    if (!pending_.empty()) {
      const std::size_t item = pending_.front();
      pending_.pop_front();
      w.state = State::kRunning;
      w.item = item;
      out.push_back({w.rank, static_cast<int>(item), !lost_with_[item].empty()});
    } else if (unfinished() == 0) {
      w.state = State::kStopped;
      out.push_back({w.rank, kStop, false});
    }
  }
  return out;
}

std::vector<ItemDispatch::Loss> ItemDispatch::lose_silent(double now) {
  std::vector<Loss> out;
  for (Worker& w : workers_) {
    if (w.state == State::kStopped || w.state == State::kLost || now - w.last_heard <= timeout_) continue;
    const bool was_running = w.state == State::kRunning;
    w.state = State::kLost;
    Loss loss{w.rank, -1, false};
    if (was_running && !finished_[w.item]) {
      loss.item = static_cast<int>(w.item);
      std::vector<int>& lost = lost_with_[w.item];
      lost.push_back(w.rank);
      if (lost.size() < 2) {
        loss.retried = true;
        pending_.push_front(w.item);
      } else {
        ItemOutcome& o = outcomes_[w.item];
        o.status = ItemStatus::kFailed;
        o.exit_class = 3;
        o.error = "lost twice: " + ranks_text(lost) + " stopped responding (silent for more than " +
                  message_number(timeout_, 3) + " s) while running it; a rerun of the batch runs it again";
        finished_[w.item] = true;
        ++finished_count_;
      }
    }
    out.push_back(loss);
  }
  return out;
}

bool ItemDispatch::over() const {
  return std::all_of(workers_.begin(), workers_.end(),
                     [](const Worker& w) { return w.state == State::kStopped || w.state == State::kLost; });
}

std::vector<std::size_t> ItemDispatch::abandon() {
  std::vector<std::size_t> out;
  if (!over()) return out;
  std::vector<int> lost;
  for (const Worker& w : workers_)
    if (w.state == State::kLost) lost.push_back(w.rank);
  for (std::size_t item = 0; item < outcomes_.size(); ++item) {
    if (finished_[item]) continue;
    ItemOutcome& o = outcomes_[item];
    o.status = ItemStatus::kFailed;
    o.exit_class = 3;
    o.error = lost_with_[item].empty()
                  ? "not run: every worker rank stopped responding (" + ranks_text(lost) + ")"
                  : "lost: " + ranks_text(lost_with_[item]) +
                        " stopped responding while running it and no worker rank was left to retry it";
    o.error += "; a rerun of the batch runs it";
    finished_[item] = true;
    ++finished_count_;
    out.push_back(item);
  }
  pending_.clear();
  return out;
}

std::vector<int> ItemDispatch::waiting() const {
  std::vector<int> out;
  for (const Worker& w : workers_)
    if (w.state == State::kWaiting) out.push_back(w.rank);
  return out;
}

bool ItemDispatch::lost(int rank) const {
  const Worker* w = find(rank);
  return w != nullptr && w->state == State::kLost;
}

}  // namespace hydroid::batch
