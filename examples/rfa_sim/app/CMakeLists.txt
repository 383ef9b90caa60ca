# pbvr-rfa: filled in by the main-job work (app/).
