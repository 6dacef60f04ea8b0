// ItemDispatch, rank 0's bookkeeping under `mpirun hydroid batch`, driven by hand with made-up
// times (seconds): items in order to free workers, a silent worker lost after the timeout and its
// item retried first (rerun even if up to date) on the next free worker, an item failed when its
// second rank is lost too, a late result from a lost rank counted once, and the items left when
// no worker remains.

#include "ident/batch/item_dispatch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hydroid::batch {
namespace {

using ::testing::HasSubstr;
using Order = ItemDispatch::Order;

ItemOutcome done(double seconds) {
  ItemOutcome o;
  o.status = ItemStatus::kDone;
  o.seconds = seconds;
  return o;
}

std::vector<std::pair<int, int>> rank_item(const std::vector<Order>& orders) {
  std::vector<std::pair<int, int>> out;
  for (const Order& o : orders) out.emplace_back(o.rank, o.item);
  return out;
}

using Pairs = std::vector<std::pair<int, int>>;
constexpr int kStop = ItemDispatch::kStop;

/// `losses` is one loss: `rank`, with `item` (-1: none), retried or not.
void expect_one_loss(const std::vector<ItemDispatch::Loss>& losses, int rank, int item, bool retried) {
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_EQ(losses[0].rank, rank);
  EXPECT_EQ(losses[0].item, item);
  EXPECT_EQ(losses[0].retried, retried);
}

/// `items` items for ranks 1 and 2 (timeout 3 s), both asking at t = 0 and given what there is:
/// rank 1 item 0, rank 2 item 1 (if any).
ItemDispatch started_on_two_ranks(std::size_t items) {
  ItemDispatch d(items, {1, 2}, 3.0, 0.0);
  d.ready(1);
  d.ready(2);
  d.orders();
  return d;
}

TEST(ItemDispatch, HandsItemsInOrderAndStopsWorkersAfterTheLast) {
  ItemDispatch d(3, {1, 2}, 3.0, 0.0);
  EXPECT_TRUE(d.orders().empty());  // nobody asked yet
  d.ready(1);
  d.ready(2);
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{1, 0}, {2, 1}}));
  EXPECT_TRUE(d.finished(1, 0, done(1.0)));
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{1, 2}}));
  EXPECT_TRUE(d.finished(2, 1, done(1.0)));
  // Item 2 is still running: rank 2 waits (it may be needed for a retry).
  EXPECT_TRUE(d.orders().empty());
  EXPECT_EQ(d.waiting(), (std::vector<int>{2}));
  EXPECT_TRUE(d.finished(1, 2, done(1.0)));
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{1, kStop}, {2, kStop}}));
  EXPECT_TRUE(d.over());
  EXPECT_TRUE(d.abandon().empty());
  for (const ItemOutcome& o : d.outcomes()) {
    EXPECT_EQ(o.status, ItemStatus::kDone);
    EXPECT_EQ(o.note, "");
  }
}

TEST(ItemDispatch, SilentRankIsLostAndItsItemRetriedFirstOnTheNextFreeRank) {
  ItemDispatch d = started_on_two_ranks(3);
  d.heard(1, 2.5);
  d.heard(2, 5.0);
  EXPECT_TRUE(d.lose_silent(5.5).empty());  // 3 s since rank 1's heartbeat: not more than the timeout
  d.heard(2, 5.5);
  d.finished(2, 1, done(5.5));
  const std::vector<Order> third = d.orders();
  ASSERT_EQ(rank_item(third), (Pairs{{2, 2}}));
  EXPECT_FALSE(third[0].rerun);
  expect_one_loss(d.lose_silent(6.0), 1, 0, true);
  EXPECT_TRUE(d.lost(1));
  d.heard(2, 7.0);
  d.finished(2, 2, done(1.5));
  const std::vector<Order> retry = d.orders();
  ASSERT_EQ(rank_item(retry), (Pairs{{2, 0}}));
  EXPECT_TRUE(retry[0].rerun);
  EXPECT_TRUE(d.finished(2, 0, done(1.0)));
  EXPECT_EQ(d.outcomes()[0].note, "retried on rank 2: rank 1 stopped responding while running it");
  EXPECT_EQ(d.outcomes()[0].status, ItemStatus::kDone);
  EXPECT_EQ(d.outcomes()[1].note, "");
  // Rank 1 was only slow after all: its result comes too late to count, and it gets no order.
  EXPECT_FALSE(d.finished(1, 0, done(9.0)));
  EXPECT_EQ(d.outcomes()[0].seconds, 1.0);
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{2, kStop}}));
  EXPECT_TRUE(d.over());
}

TEST(ItemDispatch, ItemFailsWhenItsSecondRankIsLost) {
  ItemDispatch d = started_on_two_ranks(1);  // rank 1: item 0; rank 2 waits
  d.heard(2, 3.5);
  expect_one_loss(d.lose_silent(3.5), 1, 0, true);
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{2, 0}}));
  expect_one_loss(d.lose_silent(7.0), 2, 0, false);
  const ItemOutcome& o = d.outcomes()[0];
  EXPECT_EQ(o.status, ItemStatus::kFailed);
  EXPECT_EQ(o.exit_class, 3);
  EXPECT_EQ(o.error,
            "lost twice: ranks 1 and 2 stopped responding (silent for more than 3 s) while running it; a rerun of "
            "the batch runs it again");
  EXPECT_TRUE(d.over());
  EXPECT_EQ(d.unfinished(), 0u);
}

TEST(ItemDispatch, LateResultOfALostRankCountsWhenTheItemHasNotFinishedElsewhere) {
  ItemDispatch d = started_on_two_ranks(2);
  d.heard(2, 4.0);
  expect_one_loss(d.lose_silent(4.0), 1, 0, true);  // item 0 waits for a free rank
  EXPECT_TRUE(d.finished(1, 0, done(4.5)));
  EXPECT_THAT(d.outcomes()[0].note, HasSubstr("rank 1 finished it after it had been given up as lost"));
  d.heard(1, 4.6);
  EXPECT_TRUE(d.lost(1));  // stays lost: it was told to stop
  d.finished(2, 1, done(5.0));
  // Item 0 is not handed out again.
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{2, kStop}}));
  EXPECT_TRUE(d.over());
}

TEST(ItemDispatch, WaitingRankThatFallsSilentLosesNoItem) {
  ItemDispatch d = started_on_two_ranks(1);  // rank 1: item 0; rank 2 waits
  d.heard(1, 3.5);
  expect_one_loss(d.lose_silent(3.5), 2, -1, false);
  EXPECT_TRUE(d.waiting().empty());
  d.finished(1, 0, done(3.0));
  EXPECT_EQ(rank_item(d.orders()), (Pairs{{1, kStop}}));
  EXPECT_TRUE(d.over());
}

TEST(ItemDispatch, ItemsLeftWhenNoWorkerRemainsFail) {
  ItemDispatch d(3, {1}, 2.0, 0.0);
  d.ready(1);
  d.orders();  // item 0
  EXPECT_FALSE(d.over());
  EXPECT_TRUE(d.abandon().empty());  // not while a worker is left
  d.lose_silent(2.5);
  EXPECT_TRUE(d.over());
  EXPECT_EQ(d.abandon(), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(d.outcomes()[0].error,
            "lost: rank 1 stopped responding while running it and no worker rank was left to retry it; a rerun of "
            "the batch runs it");
  EXPECT_EQ(d.outcomes()[2].error, "not run: every worker rank stopped responding (rank 1); a rerun of the batch runs it");
  for (const ItemOutcome& o : d.outcomes()) {
    EXPECT_EQ(o.status, ItemStatus::kFailed);
    EXPECT_EQ(o.exit_class, 3);
  }
  EXPECT_EQ(d.unfinished(), 0u);
}

}  // namespace
}  // namespace hydroid::batch
