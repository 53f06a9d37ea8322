// The landing page: only the simulated-data banner is live here.
import { checkDemo } from './ui.js';
checkDemo();
