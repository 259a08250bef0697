# tests of mcap
