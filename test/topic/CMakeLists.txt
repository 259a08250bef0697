# tests of topic
