import { defineTuftPicker } from 'tuft/picker';

defineTuftPicker();
