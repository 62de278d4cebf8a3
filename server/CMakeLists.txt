# Shore server (map building, tile store, relocalization, DDS service): built by the shore-side and service
# issues. Nothing is built here yet.
