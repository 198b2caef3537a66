"""The time-stepped microgrid: PV and wind into the charger, the charger into the bank, loads out of it.

One numba function, `run_steps`, advances everything by n steps of dt (0.05 s in the loop) and writes
one record every `record_every` steps. Slow states only (spec section 3): the bank's it, i* and Exp, the
charger's stage and MPPT duty, the wind rotor's speed and the boost's MPPT duty, the low-voltage
disconnect and the protection latch. Everything else is algebraic at each step.

The arrays are laid out by the index constants below so that Python (the bench, the CLI) and the
compiled loop agree on them; `MicrogridModel` in `model.py` is the readable face of this module.
"""
from __future__ import annotations

import math

from numba import njit

from labpanel.engines.plants.microgrid.battery import block_step, block_voltage
from labpanel.engines.plants.microgrid.wind import aero_torque

# ---- state ---------------------------------------------------------------------------------------
S_T, S_IT, S_ISTAR, S_EXP = 0, 1, 2, 3
S_DUTY, S_MPPT_DIR, S_MPPT_PREV, S_MPPT_TIMER = 4, 5, 6, 7
S_STAGE, S_STAGE_TIMER = 8, 9
S_OMEGA, S_BOOST_D = 10, 11  # rotor speed (rad/s); the duty the wind boost applies
# 12-14 spare
S_LVD, S_TRIP = 15, 16
# last step's readings
S_VBAT, S_ICH, S_IBANK, S_VIN, S_IPV, S_PPV, S_PWIND, S_ILOAD, S_PLOAD = 17, 18, 19, 20, 21, 22, 23, 24, 25
S_PAERO, S_VDC_WIND, S_IDC_WIND, S_DUTY_APPLIED, S_LIMITED, S_PINV = 26, 27, 28, 29, 30, 31
N_STATE = 32

# ---- inputs (held over one call) -----------------------------------------------------------------
U_CONVERTING = 0  # 1: charger on, PWM on, MCB closed, protection clear, input and output patched
U_MPPT = 1  # 1: the MPPT switch is on (perturb and observe sets the duty)
U_DUTY = 2  # the PWM generator's duty (manual)
U_STAGE_CONTROL = 3  # 1: the charger's current and voltage limits act (normal); 0: instructor "limits off"
U_PV_CONNECTED = 4
U_WIND_CONNECTED = 5
U_WIND_SPEED = 6  # m/s
U_FURLING = 7  # 1: furling above the furl speed
U_LOAD_CONDUCTANCE = 8  # S, resistive DC loads switched on (before the disconnect)
U_INVERTER_POWER = 9  # W drawn by the inverters from the DC bus (before the disconnect)
U_OUTPUT_OPEN = 10  # 1: the charger would convert but its output is not patched to the bank
U_BATTERY_CONNECTED = 11  # 1: the bank is on the bus (always, in the rig)
N_INPUT = 12

# ---- parameters ----------------------------------------------------------------------------------
(P_E0, P_R, P_K, P_KCH, P_A, P_B, P_Q, P_TAU, P_ETA_C, P_BLOCKS, P_NOMINAL_AH,
 P_LVD, P_RECONNECT, P_ETA, P_DUTY_MAX, P_MPPT_PERIOD, P_MPPT_STEP, P_IN_LIMIT, P_OUT_LIMIT, P_I_LIMIT,
 P_V_ABS, P_V_FLOAT, P_BULK_SOC, P_ABS_END_I, P_ABS_MAX_S, P_REBULK_SOC,
 P_RHO, P_RADIUS, P_ETA_MECH, P_BETA, P_J, P_KE, P_POLES, P_RS, P_LS, P_VD, P_RL, P_VSW, P_DB_MAX,
 P_SPARE_1, P_SPARE_2, P_FURL) = range(42)
N_PARAM = 42

# ---- records -------------------------------------------------------------------------------------
R_T, R_SOC, R_VBAT, R_ICH, R_IBANK, R_VIN, R_IPV, R_PPV, R_PWIND, R_STAGE, R_DUTY, R_OMEGA, R_TRIP = range(13)
N_RECORD = 13

TRIP_INPUT_OV, TRIP_OUTPUT_OV, TRIP_OUTPUT_OC = 1, 2, 3


@njit(cache=True)
def pv_power_at(v, pv_i, dv):
    """Array power (W) at voltage v from the uniformly sampled I-V table (0..Voc)."""
    if v <= 0.0:
        return 0.0
    x = v / dv
    k = int(x)
    if k >= pv_i.shape[0] - 1:
        return 0.0
    f = x - k
    return v * max(pv_i[k] + f * (pv_i[k + 1] - pv_i[k]), 0.0)


@njit(cache=True)
def _pv_voltage_for_power(power, v_lo, voc, pv_i, dv, hint):
    """On the Voc side of the MPP the power falls with V: bisect for the voltage giving `power`.

    `hint` is last step's answer: a limit holds the point nearly still, so a 1 V bracket around it
    usually holds the root and 20 halvings reach a micro-volt.
    """
    lo, hi = v_lo, voc
    iterations = 40
    if v_lo < hint - 0.5 and hint + 0.5 < voc:
        if pv_power_at(hint - 0.5, pv_i, dv) > power > pv_power_at(hint + 0.5, pv_i, dv):
            lo, hi = hint - 0.5, hint + 0.5
            iterations = 20
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if pv_power_at(mid, pv_i, dv) > power:
            lo = mid
        else:
            hi = mid
    return hi  # the side where the power is at most `power`: a limit is never overshot


@njit(cache=True)
def _wind_current(omega, v_bus, wind_curve, dw, p):
    """The boost's MPPT at rotor speed ω into the bus v_bus: (I_dc, V_dc, duty).

    It loads the generator with the power the chain's steady MPP takes at this speed (`wind_curve`,
    P_em against ω, sampled every dw rad/s): where that curve meets the turbine's P(ω) the rotor
    settles, at the maximum DC power of every wind speed. Its inner loop sets
    D = 1 − (V_dc − I·r_L − V_sw)/V_bus; at D_max it cannot pull the rectifier lower.
    """
    e_ll = math.sqrt(3.0) * p[P_KE] * omega
    r_eq = 3.0 / math.pi * p[P_POLES] * omega * p[P_LS] + 2.0 * p[P_RS]
    v0 = 3.0 * math.sqrt(2.0) / math.pi * e_ll - 2.0 * p[P_VD]
    if v0 <= 0.0:
        return 0.0, 0.0, 0.0
    x = omega / dw
    k = min(int(x), wind_curve.shape[0] - 2)
    target = wind_curve[k] + (x - k) * (wind_curve[k + 1] - wind_curve[k])
    # P_em(I) = (v0 − r_eq·I + 2·V_d + 2·R_s·I)·I = target: the smaller root (the stable side)
    a = r_eq - 2.0 * p[P_RS]
    b = v0 + 2.0 * p[P_VD]
    disc = b * b - 4.0 * a * max(target, 0.0)
    i = (b - math.sqrt(disc)) / (2.0 * a) if disc > 0.0 else b / (2.0 * a)
    v_dc = v0 - r_eq * i
    duty = 1.0 - (v_dc - i * p[P_RL] - p[P_VSW]) / v_bus
    if duty > p[P_DB_MAX]:
        duty = p[P_DB_MAX]
        i = max((v0 - (1.0 - duty) * v_bus - p[P_VSW]) / (r_eq + p[P_RL]), 0.0)
        v_dc = v0 - r_eq * i
    elif duty < 0.0:
        duty = 0.0
        i = max((v0 - v_bus - p[P_VSW]) / (r_eq + p[P_RL]), 0.0)
        v_dc = v0 - r_eq * i
    return i, v_dc, duty


@njit(cache=True)
def bank_voltage(i, s, p):
    return p[P_BLOCKS] * block_voltage(i / 1.0, s[S_IT], s[S_ISTAR], s[S_EXP], p[P_E0], p[P_R], p[P_K], p[P_KCH], p[P_Q])


@njit(cache=True)
def run_steps(s, u, p, pv_i, dv, wind_curve, dw, n_steps, dt, record_every, records):
    """Advance the state `s` by n_steps of dt seconds with inputs `u`; returns the number of records written."""
    voc = dv * (pv_i.shape[0] - 1) if u[U_PV_CONNECTED] > 0.5 else 0.0
    r_bank = p[P_BLOCKS] * p[P_R]
    n_rec = 0
    for step in range(n_steps):
        v0 = bank_voltage(0.0, s, p)  # the bank's voltage with no current, in its present state
        v_est = s[S_VBAT] if s[S_VBAT] > 1.0 else v0
        stage = int(s[S_STAGE])
        converting = u[U_CONVERTING] > 0.5 and s[S_TRIP] == 0.0
        loads_on = s[S_LVD] == 0.0
        g_load = u[U_LOAD_CONDUCTANCE] if loads_on else 0.0
        p_inv = u[U_INVERTER_POWER] if loads_on else 0.0
        i_inv = p_inv / v_est

        duty = 0.0
        v_pv = voc
        p_pv = 0.0
        p_wind = 0.0
        i_wind = 0.0
        v_dc_wind = 0.0
        i_ch = 0.0
        limited = False
        if converting:
            duty = s[S_DUTY] if u[U_MPPT] > 0.5 else u[U_DUTY]
            v_in = v_est * (1.0 - duty) / duty if duty > 0.0 else 1e9
            if voc > 0.0 and v_in < voc:
                v_pv = v_in
                p_pv = pv_power_at(v_in, pv_i, dv)
            if u[U_WIND_CONNECTED] > 0.5:
                v_bus = min(v_in, max(voc, 600.0))
                i_wind, v_dc_wind, d_boost = _wind_current(s[S_OMEGA], v_bus, wind_curve, dw, p)
                s[S_BOOST_D] = d_boost
                v_dc_wind = max(v_dc_wind, 0.0)
                p_wind = max(v_dc_wind - i_wind * p[P_RL] - p[P_VSW], 0.0) * i_wind
            p_in = p_pv + p_wind
            i_ch = p[P_ETA] * p_in / v_est
            # the charger's own limits (they only ever take power away)
            i_lim = 1e9
            if u[U_STAGE_CONTROL] > 0.5:
                i_lim = p[P_I_LIMIT]
                if stage != 0:
                    v_set = p[P_V_ABS] if stage == 1 else p[P_V_FLOAT]
                    i_load = g_load * v_est
                    i_lim = min(i_lim, max(i_load + i_inv - (v0 - v_set) / r_bank, 0.0))
            if i_ch > i_lim:
                limited = True
                p_needed = i_lim * v_est / p[P_ETA]
                if p_wind >= p_needed:
                    if p_wind > 0.0:
                        i_wind *= p_needed / p_wind
                    p_wind = p_needed
                    p_pv = 0.0
                    v_pv = voc
                else:
                    v_lo = v_pv
                    v_pv = _pv_voltage_for_power(p_needed - p_wind, v_lo, voc, pv_i, dv, s[S_VIN])
                    p_pv = pv_power_at(v_pv, pv_i, dv)
                i_ch = p[P_ETA] * (p_pv + p_wind) / v_est
            duty_applied = v_est / (v_est + v_pv) if v_pv > 0.0 else duty
            v_rail = v_pv if voc > 0.0 else min(v_in, 600.0)
        else:
            duty_applied = 0.0
            v_rail = voc
            if u[U_WIND_CONNECTED] > 0.5:  # unloaded, the boost stops and its diode passes the rectifier's voltage
                v_rail = max(v_rail, 3.0 * math.sqrt(6.0) / math.pi * p[P_KE] * s[S_OMEGA] - 2.0 * p[P_VD])
        # the bus: V = v0 − R·(G·V + i_inv − i_ch)
        v_bat = (v0 - r_bank * (i_inv - i_ch)) / (1.0 + r_bank * g_load)
        i_load = g_load * v_bat
        i_bank = i_load + i_inv - i_ch  # + discharges the bank

        # protections (latching until the reset button)
        if converting:
            if v_pv > p[P_IN_LIMIT]:
                s[S_TRIP] = TRIP_INPUT_OV
            elif u[U_OUTPUT_OPEN] > 0.5 and p_pv + p_wind > 0.0:
                s[S_TRIP] = TRIP_OUTPUT_OV
            elif v_bat > p[P_OUT_LIMIT]:
                s[S_TRIP] = TRIP_OUTPUT_OV
            elif i_ch > p[P_I_LIMIT] * 1.0000001:
                s[S_TRIP] = TRIP_OUTPUT_OC
            if s[S_TRIP] != 0.0:
                i_ch = 0.0
                i_bank = i_load + i_inv
                v_bat = (v0 - r_bank * i_inv) / (1.0 + r_bank * g_load)

        # low-voltage disconnect: loads and inverters off below 262.5 V, back once the bank recovers
        if loads_on and v_bat < p[P_LVD] and i_bank > 0.0:
            s[S_LVD] = 1.0
        elif not loads_on and v0 >= p[P_RECONNECT]:
            s[S_LVD] = 0.0

        # charging stages
        soc = 1.0 - s[S_IT] / p[P_NOMINAL_AH]
        if converting and s[S_TRIP] == 0.0:
            if stage == 0:
                if v_bat >= p[P_V_ABS] or soc >= p[P_BULK_SOC]:
                    s[S_STAGE] = 1.0
                    s[S_STAGE_TIMER] = 0.0
            elif stage == 1:
                s[S_STAGE_TIMER] += dt
                if s[S_STAGE_TIMER] >= p[P_ABS_MAX_S] or (i_ch < p[P_ABS_END_I] and s[S_STAGE_TIMER] > 60.0):
                    s[S_STAGE] = 2.0
            elif soc < p[P_REBULK_SOC]:
                s[S_STAGE] = 0.0

        # perturb and observe on the charger's duty (held while a limit acts)
        if converting and u[U_MPPT] > 0.5:
            s[S_MPPT_TIMER] += dt
            if s[S_MPPT_TIMER] >= p[P_MPPT_PERIOD] - 1e-9:
                s[S_MPPT_TIMER] = 0.0
                power = p_pv + p_wind
                if not limited:
                    if power < s[S_MPPT_PREV]:
                        s[S_MPPT_DIR] = -s[S_MPPT_DIR]
                    d = s[S_DUTY] + s[S_MPPT_DIR] * p[P_MPPT_STEP]
                    s[S_DUTY] = min(max(d, p[P_MPPT_STEP]), p[P_DUTY_MAX])
                s[S_MPPT_PREV] = power

        # wind rotor and the boost's own perturb and observe
        v_wind = u[U_WIND_SPEED]
        if u[U_FURLING] > 0.5 and v_wind > p[P_FURL]:
            v_wind = p[P_FURL]
        omega = s[S_OMEGA]
        torque = aero_torque(omega, v_wind, p[P_RHO], p[P_RADIUS], p[P_ETA_MECH], p[P_BETA])
        p_aero = torque * omega
        p_em = (v_dc_wind + 2.0 * p[P_VD] + 2.0 * p[P_RS] * i_wind) * i_wind
        torque_em = p_em / omega if omega > 1e-6 else 0.0
        s[S_OMEGA] = max(omega + dt * (torque - torque_em) / p[P_J], 0.0)

        # the bank (all 25 blocks alike: one block's state, the current is the same in each)
        it, i_star, exp_zone = block_step(i_bank, s[S_IT], s[S_ISTAR], s[S_EXP], dt, p[P_A], p[P_B], p[P_Q],
                                          p[P_TAU], p[P_ETA_C])
        s[S_IT] = it
        s[S_ISTAR] = i_star
        s[S_EXP] = exp_zone
        s[S_T] += dt

        s[S_VBAT] = v_bat
        s[S_ICH] = i_ch
        s[S_IBANK] = i_bank
        s[S_VIN] = max(v_rail, 0.0)
        s[S_IPV] = p_pv / v_pv if v_pv > 0.0 else 0.0
        s[S_PPV] = p_pv
        s[S_PWIND] = p_wind
        s[S_ILOAD] = i_load
        s[S_PLOAD] = i_load * v_bat
        s[S_PAERO] = p_aero
        s[S_VDC_WIND] = v_dc_wind
        s[S_IDC_WIND] = i_wind
        s[S_DUTY_APPLIED] = duty_applied
        s[S_LIMITED] = 1.0 if limited else 0.0
        s[S_PINV] = p_inv

        if record_every > 0 and (step + 1) % record_every == 0 and n_rec < records.shape[0]:
            r = records[n_rec]
            r[R_T] = s[S_T]
            r[R_SOC] = 1.0 - s[S_IT] / p[P_NOMINAL_AH]
            r[R_VBAT] = v_bat
            r[R_ICH] = i_ch
            r[R_IBANK] = i_bank
            r[R_VIN] = s[S_VIN]
            r[R_IPV] = s[S_IPV]
            r[R_PPV] = p_pv
            r[R_PWIND] = p_wind
            r[R_STAGE] = s[S_STAGE]
            r[R_DUTY] = duty_applied
            r[R_OMEGA] = s[S_OMEGA]
            r[R_TRIP] = s[S_TRIP]
            n_rec += 1
    return n_rec
