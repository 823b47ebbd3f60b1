/**
 * Synthesis (thesis 4.4; docs/synthesis.md): a Markov controller walks a recording's motion
 * graph and drives a figure toward a target. Pure computation, no DOM.
 *
 *   const source = synthesisSource(clip);                   // the recording as material
 *   const model = buildSynthesisModel(source, graph);       // its paths, pruned to one component
 *   const c = createSynthesisController(model, { seed: 1 });
 *   c.reset([0, 0], 0); c.setTarget(3, 0);
 *   const frame = c.step();                                 // frame by frame, or:
 *   const rec = recordSynthesis(c, { seconds: 30 });        // a Clip of the synthesized motion
 *   writeAmc(rec.clip, asf); writeBvh(rec.clip);
 */
export { synthesisSource, clipIndex, type SynthesisSource } from './source';
export { MIN_DWELL_S, type SynthesisPath, type SynthesisState, type Traversal } from './paths';
export { DEFAULT_RETURNS, type ReturnOptions } from './returns';
export { buildSynthesisModel, type ModelOptions, type SynthesisModel } from './model';
export { endPose, inBody, onFloor, Placement, wrapAngle, type FloorPose } from './floor';
export { STILL_MOVE_M, steeringReport, steeringTurn, type SteeringReport } from './steering';
export {
  DEFAULT_MARKOV, MarkovWalk, markovWeight, transitionMatrix, transitionRow,
  type DriveMode, type MarkovOptions, type PlannedPath, type Situation, type TransitionRow,
} from './markov';
export { DEFAULT_PLAY, PathPlayer, type BlendMethod, type PlayOptions, type SynthesisFrame } from './player';
export { createSynthesisController, reachedText, type ControllerOptions, type PlayedPath, type SynthesisController, type SynthesisStatus } from './controller';
export { pathSequence, playedAt, recordingInChunks, recordSynthesis, type PathEntry, type RecordOptions, type SynthesisRecording } from './record';
export { footSkate, frameJumps, maxTransitionJumpDeg, pathSteps, playedSteps, SKATE, sourceMaxJumpDeg, type SkateOptions } from './measures';
export { footJoints, floorHeight, footholds, lowestJoint } from './feet';
export { seededRandom, drawIndex, type Random } from './random';
export { writeAmc } from './amcWriter';
export { writeBvh } from './bvhWriter';
export {
  buildSpriteModel, createSpriteController, defaultSpriteOptions, recordSpriteWalk, spriteRow,
  type SpriteController, type SpriteFrame, type SpriteModel, type SpriteMode, type SpriteOptions, type SpritePath,
  type SpriteStatus, type SpriteTrack, type SpriteWalk,
} from './sprite';
