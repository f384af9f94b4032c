// Every field of every struct of idl/barsim.idl, listed once, with the
// barsim value (runtime/protocol/messages.hpp) it travels from; and every constant of
// the IDL with barsim's value for it. Both middlewares' converters and their
// static checks are made from these tables (runtime/transport/field_codec.hpp), in the
// manner of MuJoCo's mjxmacro.h: a field added here travels on both.
//
// BARSIM_FIELDS_<IDL struct>(X, A, S, F) lists the struct's fields in IDL
// order, each with an expression of `v`, the barsim value:
//   X(kind, field, value)         one field
//   A(kind, field, count, value)  a fixed array of count elements; value is element i's (an int)
//   S(field, bound, value)        a sequence of at most bound structs; value is a std::vector
//   F(list, value)                the fields an X-macro list(X(name, ...)) names, flat on the
//                                 wire, as the members of value of the same names (numbers)
// where kind is one of runtime/transport/field_codec.hpp's element kinds: Number (copied
// as it is), Enum (an enumerator as its underlying integer: an int32, or the
// octet of CableEvent.kind), Clock (ClockMode as RUN_CLOCK_*),
// Text, Nested (a struct with a table of its own).
#pragma once

#include <cstdint>

#include "core/control/gains.hpp"
#include "core/control/saturation.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/topics.hpp"

/// The structs that travel only inside messages, as X(type, idl) like
/// BARSIM_MESSAGE_TYPES: barsim's type and the IDL struct.
// clang-format off
#define BARSIM_NESTED_TYPES(X)          \
  X(Vector3,        Vec3)               \
  X(Measurement,    Measurement)        \
  X(VehicleCommand, AgentCommand)       \
  X(HeldCommand,    HeldCommand)       \
  X(CableEvent,     CableEvent)
// clang-format on

// clang-format off
#define BARSIM_FIELDS_Vec3(X, A, S, F) \
  X(Number, x, v(0))                   \
  X(Number, y, v(1))                   \
  X(Number, z, v(2))

#define BARSIM_FIELDS_Measurement(X, A, S, F) \
  X(Nested, p_vehicle, v.p_vehicle)           \
  X(Nested, v_vehicle, v.v_vehicle)           \
  X(Nested, n,         v.n)                   \
  X(Number, yaw_rate,  v.yaw_rate)

#define BARSIM_FIELDS_AgentCommand(X, A, S, F) \
  X(Nested, u,         v.u)                    \
  X(Nested, thrust,    v.thrust)               \
  X(Nested, r,         v.r)                    \
  X(Number, xi,        v.xi)                   \
  X(Number, saturated, v.saturated)            \
  X(Nested, r_next,    v.r_next)               \
  X(Number, xi_next,   v.xi_next)              \
  X(Nested, measured,  v.measured)

#define BARSIM_FIELDS_HeldCommand(X, A, S, F) \
  X(Number, step,    v.step)                  \
  X(Number, age,     v.age)                   \
  X(Nested, command, v.command)

#define BARSIM_FIELDS_CableEvent(X, A, S, F)   \
  X(Number, t,           v.t)                  \
  X(Number, cable,       v.cable)              \
  X(Enum,   kind,        v.kind)               \
  X(Number, impulse,     v.impulse)            \
  X(Number, energy_lost, v.energy_lost)        \
  X(Number, taut_after,  v.taut_after)

// The mechanical state (core/model/state.hpp) part by part, as the IDL
// names the parts: one walk of the state for any type that copies it.
#define BARSIM_MECHANICAL_STATE_FIELDS(X, A, state)    \
  X(Nested, p,         state.p())                      \
  X(Nested, n,         state.n())                      \
  X(Nested, v,         state.v())                      \
  X(Nested, w,         state.w())                      \
  A(Nested, p_vehicle, kVehicles, state.p_vehicle(i))  \
  A(Nested, v_vehicle, kVehicles, state.v_vehicle(i))

#define BARSIM_FIELDS_SystemState(X, A, S, F)                       \
  X(Number, step,              v.step)                              \
  X(Number, t,                 v.t)                                 \
  BARSIM_MECHANICAL_STATE_FIELDS(X, A, v.x)                         \
  A(Number, tension,           kVehicles, v.tension[i])             \
  X(Number, residual,          v.residual)                          \
  X(Number, lateness,          v.lateness)                          \
  A(Nested, held,              kVehicles, v.held[i])                \
  X(Number, rejected_commands, v.rejected_commands)                 \
  X(Number, flags,             v.flags)                             \
  A(Number, taut,              kVehicles, v.cables.taut[i])         \
  A(Number, impulse,           kVehicles, v.cables.impulse[i])      \
  A(Nested, cable_events,      kMaxCableEvents, v.cables.events[i]) \
  X(Number, cable_event_count, v.cables.event_count)

#define BARSIM_FIELDS_StateBatch(X, A, S, F) \
  S(states, StateBatch::kCapacity, v.states)

#define BARSIM_FIELDS_VehicleCommand(X, A, S, F) \
  X(Number, vehicle_id,  v.vehicle_id)           \
  X(Number, step,        v.step)                 \
  X(Number, incarnation, v.incarnation)          \
  X(Nested, command,     v.command)

#define BARSIM_FIELDS_VehicleMeasurement(X, A, S, F) \
  X(Number, vehicle_id, v.vehicle_id)                \
  X(Number, step,       v.step)                      \
  X(Nested, measured,   v.measured)

#define BARSIM_FIELDS_Setpoint(X, A, S, F)              \
  X(Number, sequence_number, v.sequence)                \
  X(Number, effective_time,  v.time)                    \
  X(Nested, position,        v.setpoint.p_W)            \
  X(Number, yaw,             v.setpoint.yaw)            \
  X(Number, pitch,           v.setpoint.pitch)          \
  X(Number, normal_force,    v.setpoint.normal_force)   \
  X(Text,   label,           v.label)

#define BARSIM_FIELDS_Disturbance(X, A, S, F) \
  X(Number, sequence_number, v.sequence)      \
  X(Number, effective_time,  v.time)          \
  X(Number, duration,        v.duration)      \
  X(Enum,   target,          v.target)        \
  X(Nested, force,           v.force)         \
  X(Number, bar_offset,      v.bar_offset)    \
  X(Text,   label,           v.label)

#define BARSIM_FIELDS_TimeGrant(X, A, S, F)          \
  X(Number, horizon_step,        v.horizon_step)     \
  X(Number, horizon_time,        v.horizon_time)     \
  X(Number, setpoints_issued,    v.setpoints_issued) \
  X(Number, disturbances_issued, v.disturbances_issued)

#define BARSIM_FIELDS_Progress(X, A, S, F) \
  X(Number, step,     v.step)              \
  X(Number, t,        v.t)                 \
  X(Number, recorder, v.recorder)

#define BARSIM_FIELDS_Status(X, A, S, F)   \
  X(Enum,   role,        v.role)           \
  X(Number, id,          v.id)             \
  X(Number, incarnation, v.incarnation)    \
  X(Enum,   phase,       v.phase)          \
  X(Number, step,        v.step)           \
  X(Text,   origin,      v.origin)         \
  X(Text,   message,     v.message)

#define BARSIM_FIELDS_Assignment(X, A, S, F) \
  X(Number, vehicle_id,  v.vehicle_id)       \
  X(Number, incarnation, v.incarnation)      \
  X(Text,   origin,      v.origin)           \
  X(Number, epoch,       v.epoch)

#define BARSIM_FIELDS_Incident(X, A, S, F) \
  X(Number, step,       v.step)            \
  X(Number, t,          v.t)               \
  X(Enum,   kind,       v.kind)            \
  X(Number, vehicle_id, v.vehicle_id)      \
  X(Number, latency,    v.latency)         \
  X(Text,   message,    v.message)         \
  X(Number, last_step,  v.last_step)

// The IDL names each gain as the scenario does (core/control/gains.hpp).
#define BARSIM_FIELDS_VehicleDescription(X, A, S, F)                                \
  X(Number, vehicle_id,        v.vehicle_id)                                        \
  X(Number, mass,              v.mass)                                              \
  X(Number, cable_length,      v.cable_length)                                      \
  X(Number, attachment,        v.attachment)                                        \
  F(BARSIM_VEHICLE_GAINS,      v.gains)                                             \
  X(Number, bar_mass_estimate, v.bar_mass_estimate)                                 \
  X(Number, mass_estimate,     v.mass_estimate)                                     \
  A(Number, saturation,        kSaturationChannels.size(), v.saturation[i])         \
  X(Nested, hover_thrust,      v.hover_thrust)                                      \
  X(Text,   origin,            v.origin)

#define BARSIM_FIELDS_Recorded(X, A, S, F) \
  X(Number, incarnation, v.incarnation)    \
  X(Number, rows,        v.rows)

#define BARSIM_FIELDS_EventReport(X, A, S, F)      \
  X(Enum,   role,            v.role)               \
  X(Number, id,              v.id)                 \
  X(Text,   origin,          v.origin)             \
  X(Enum,   kind,            v.kind)               \
  X(Number, sequence_number, v.sequence_number)    \
  X(Number, applied,         v.applied)            \
  X(Number, step,            v.step)               \
  X(Text,   reason,          v.reason)

#define BARSIM_FIELDS_RunInfo(X, A, S, F)              \
  X(Text,   run_id,             v.run_id)              \
  X(Number, incarnation,        v.incarnation)         \
  X(Number, announced_ns,       v.announced_ns)        \
  X(Text,   scenario_digest,    v.scenario_digest)     \
  X(Text,   supervisor,         v.supervisor)          \
  X(Text,   scenario,           v.scenario)            \
  X(Clock,  clock,              v.clock)               \
  X(Number, control_period,     v.control_period)      \
  X(Number, last_step,          v.last_step)           \
  X(Number, setpoints_total,    v.setpoints_total)     \
  X(Number, disturbances_total, v.disturbances_total)  \
  X(Number, recorder,           v.recorder)           \
  X(Number, seed,               v.seed)
// clang-format on

/// Every constant of idl/barsim.idl, as X(constant, barsim's value): each
/// middleware checks at compile time that its generated constant is barsim's.
// clang-format off
#define BARSIM_WIRE_CONSTANTS(X)                                           \
  X(VEHICLES,           barsim::kVehicles)                                 \
  X(ROLE_PLANT,         barsim::dds::Role::kPlant)                         \
  X(ROLE_AGENT,         barsim::dds::Role::kAgent)                         \
  X(ROLE_SUPERVISOR,    barsim::dds::Role::kSupervisor)                    \
  X(ROLE_RECORDER,      barsim::dds::Role::kRecorder)                      \
  X(ROLE_LAUNCHER,      barsim::dds::Role::kLauncher)                      \
  X(PHASE_STARTING,     barsim::dds::Phase::kStarting)                     \
  X(PHASE_READY,        barsim::dds::Phase::kReady)                        \
  X(PHASE_RUNNING,      barsim::dds::Phase::kRunning)                      \
  X(PHASE_FAILED,       barsim::dds::Phase::kFailed)                       \
  X(PHASE_DONE,         barsim::dds::Phase::kDone)                         \
  X(PHASE_STOPPED,      barsim::dds::Phase::kStopped)                      \
  X(PHASE_INTERRUPTED,  barsim::dds::Phase::kInterrupted)                  \
  X(PHASE_PAUSED,       barsim::dds::Phase::kPaused)                       \
  X(RUN_CLOCK_LOCKSTEP, barsim::dds::ClockMode::kLockstep)                 \
  X(RUN_CLOCK_REALTIME, barsim::dds::ClockMode::kRealtime)                 \
  X(STATE_FINAL,        barsim::dds::kStateFinal)                          \
  X(STATE_SLACK,        barsim::dds::kStateSlack)                          \
  X(STATE_EPILOGUE,     barsim::dds::kStateEpilogue)                       \
  X(STATE_FAULT,        barsim::dds::kStateFault)                          \
  X(TARGET_BAR,         barsim::DisturbanceTarget::kBar)                   \
  X(TARGET_VEHICLE1,    barsim::DisturbanceTarget::kVehicle1)              \
  X(TARGET_VEHICLE2,    barsim::DisturbanceTarget::kVehicle2)              \
  X(TRAJECTORY_BATCH,   barsim::dds::StateBatch::kCapacity)                \
  X(CABLE_EVENTS,       barsim::kMaxCableEvents)                           \
  X(CABLE_SLACK,        barsim::CableEventKind::kSlack)                    \
  X(CABLE_SNAP,         barsim::CableEventKind::kSnap)                     \
  X(INCIDENT_FAULT,     barsim::dds::IncidentKind::kFault)                 \
  X(INCIDENT_LOST,      barsim::dds::IncidentKind::kLost)                  \
  X(INCIDENT_REJOINED,  barsim::dds::IncidentKind::kRejoined)              \
  X(INCIDENT_REFUSED,   barsim::dds::IncidentKind::kRefused)               \
  X(INCIDENT_ROWS_LOST, barsim::dds::IncidentKind::kRowsLost)              \
  X(REPORT_SETPOINT,    barsim::dds::ReportKind::kSetpoint)                \
  X(REPORT_DISTURBANCE, barsim::dds::ReportKind::kDisturbance)             \
  X(REPORT_COMMAND,     barsim::dds::ReportKind::kCommand)
// clang-format on
