"""``crafter-stage review``: a local web page that reviews one built shot layer by layer.

``state`` reads what the page shows from the shot's layers and files (muting layers per
request, never saving); ``server`` serves it over HTTP with the page in ``page.html`` /
``page.js`` and three.js from ``.node/`` (``make setup``).
"""
