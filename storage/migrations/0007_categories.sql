-- The categories an object is found by (the category detector's words: "mug", "person"),
-- comma-separated in the order given; empty: none.
ALTER TABLE objects ADD COLUMN categories TEXT NOT NULL DEFAULT '';
