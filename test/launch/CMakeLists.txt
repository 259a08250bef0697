# tests of launch
