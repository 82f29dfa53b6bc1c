"""Body model arrays: FK, LBS, IK, markers and the marker fit (numpy; torch only for anny and the fit)."""
