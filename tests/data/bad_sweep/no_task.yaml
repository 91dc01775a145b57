# expect: sweep: has no task: give axes or random draws
name: nothing
