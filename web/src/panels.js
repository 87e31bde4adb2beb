// The page's panels, in order: grid areas of the layout first, then the tabs of
// the side panel (the first tab is shown at start). Each class declares its
// name and place (`static panel`, views/view.js); adding a panel is one file in
// views/ and one entry here (web/README.md shows an example).
import { SceneView } from './views/scene_view.js';
import { PlaybackView } from './views/playback_view.js';
import { PlotsView } from './views/plots_view.js';
import { EditorView } from './views/editor_view.js';
import { CompareView } from './views/compare_view.js';
import { RaceView } from './views/race_view.js';
import { TeachView } from './views/teach_view.js';
import { ExportView } from './views/export_view.js';

export const PANELS = [SceneView, PlaybackView, PlotsView, EditorView, CompareView, RaceView, TeachView, ExportView];
