// The caregiver feed's words (web/words.js), under Node's own test runner.
import { test } from "node:test";
import assert from "node:assert/strict";

import { describe, what } from "../../web/words.js";

const detection = (detections) => ({ kind: "DETECTION", locationName: "bed", detections });

test("a person is someone: the photo says who", () => {
  assert.equal(what({ object: "mum", category: "person" }), "someone");
  assert.equal(describe(detection([{ object: "mum", category: "person", accepted: true }])),
               "Found someone on the bed.");
});

test("anything else is named", () => {
  assert.equal(describe(detection([{ object: "glasses", accepted: true },
                                   { object: "mug", category: "mug", accepted: true }])),
               "Found the glasses and the mug on the bed.");
  assert.equal(describe(detection([{ object: "mug", category: "mug", accepted: false }])),
               "Looking at the bed: something, but not sure enough.");
});

test("a find on a level of the furniture says which", () => {
  const cabinet = (detections) => ({ kind: "DETECTION", locationName: "TV cabinet", detections });
  assert.equal(describe(cabinet([{ object: "glasses", level: "lower shelf", accepted: true }])),
               "Found the glasses on the lower shelf of the TV cabinet.");
  assert.equal(describe(cabinet([{ object: "keys", level: "top", accepted: true }])),
               "Found the keys on top of the TV cabinet.");
  assert.equal(describe(cabinet([{ object: "keys", level: "top", accepted: true },
                                 { object: "remote", level: "lower shelf", accepted: true }])),
               "Found the keys on top of the TV cabinet, the remote on the lower shelf of the " +
               "TV cabinet.");
});
