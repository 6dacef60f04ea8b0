#include "ident/core/task_runner.h"

#include "ident/core/parallel_for.h"

namespace hydroid {

void run_tasks(const TaskRunner* runner, const SharedTasks& tasks) {
  if (runner != nullptr) {
    runner->run(tasks);
    return;
  }
  parallel_for(tasks.count, tasks.threads, tasks.run);
}

}  // namespace hydroid
